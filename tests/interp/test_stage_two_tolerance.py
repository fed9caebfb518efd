"""Stage 2 works with the contact tolerance its caller passes, everywhere, and never with the
module constant that is only its default: the kind of mutation that once passed the whole suite
(the fade of a capture's held foot divided by the constant, so a film's own contact setting was
ignored there; tripling the fade changed no test).

The check is a mutation of its own: every module-level tolerance constant the inbetweener's
modules hold is set to something absurd, and the inbetweens made with an explicit tolerance
must not change by a bit."""

from __future__ import annotations

import importlib
import pkgutil

import numpy as np
import pytest

import aohm.interp
from aohm.interp import inbetween
from aohm.interp.legs import legs
from aohm.kinematics.fk import forward

from .helpers import walk_keyed_every


def _tolerance_constants():
    """(module, name) of every module-level number named like a tolerance in aohm.interp and
    in the model module that holds the film's default."""
    names = ["aohm.model.gaps"] + [f"aohm.interp.{m.name}" for m in pkgutil.iter_modules(aohm.interp.__path__)]
    found = []
    for name in names:
        module = importlib.import_module(name)
        for attr, value in vars(module).items():
            if attr.isupper() and "TOLERANCE" in attr and isinstance(value, (int, float)):
                found.append((module, attr))
    return found


@pytest.mark.parametrize("tolerance", [0.75, 1.0, 2.5])
def test_stage_two_reads_the_tolerance_it_is_given_not_a_module_constant(bvh_dir, monkeypatch, tolerance):
    film = walk_keyed_every(bvh_dir, 6)
    want, report = inbetween(film, None, plant_tolerance=tolerance)
    assert any(report.planted)  # contacts are held: stage 2 has work
    constants = _tolerance_constants()
    assert any(attr == "CONTACT_TOLERANCE" for _, attr in constants)
    for module, attr in constants:
        monkeypatch.setattr(module, attr, 1e-3 if tolerance > 1 else 40.0)
    got, _ = inbetween(film, None, plant_tolerance=tolerance)
    np.testing.assert_array_equal(got.angles, want.angles)
    np.testing.assert_array_equal(got.roots, want.roots)


def test_the_tolerance_matters_on_this_film(bvh_dir):
    """The film above is one where the tolerance changes the inbetweens (else the check would
    pass whatever stage 2 read)."""
    film = walk_keyed_every(bvh_dir, 6)
    a, _ = inbetween(film, None, plant_tolerance=1.0)
    b, _ = inbetween(film, None, plant_tolerance=1.2)
    assert not np.array_equal(a.angles, b.angles)


@pytest.mark.parametrize("tolerance", [1.0, 2.5])
def test_a_captures_held_foot_fades_from_its_own_roll_to_the_slerp_over_the_tolerance_it_is_given(bvh_dir, tolerance):
    """Where stage 1's own foot end is within half the tolerance of the held line, the ankle
    goes on stage 1's own ray from the contact (the captured roll); from the tolerance on, on
    the even slerp between the keys' directions. Both ends of the fade are checked against the
    tolerance passed, so a fade scaled by the constant, or by a multiple of the tolerance,
    fails here."""
    film = walk_keyed_every(bvh_dir, 8)
    sk = film.skeleton
    plain, _ = inbetween(film, None, stage2=False)
    held, _ = inbetween(film, None, plant_tolerance=tolerance)
    a, b = (forward(sk, f.roots, f.angles) for f in (plain, held))
    keys = film.keys
    at = np.flatnonzero(keys)
    g = np.minimum(np.cumsum(keys) - 1, len(at) - 2)
    u = (np.arange(len(film)) - at[g]) / np.diff(at)[g]
    inside = beyond = 0
    for leg in legs(sk):
        end = a.effectors[:, leg.effector]
        still = np.linalg.norm(end[at[1:]] - end[at[:-1]], axis=-1) <= tolerance  # (G,) held
        line = end[at[g]] + u[:, None] * (end[at[g + 1]] - end[at[g]])
        off = np.linalg.norm(end - line, axis=-1)
        own = a.positions[:, leg.end] - line
        put = b.positions[:, leg.end] - line
        cos = np.sum(own * put, axis=-1) / (np.linalg.norm(own, axis=-1) * np.linalg.norm(put, axis=-1))
        near = still[g] & ~keys & (off < tolerance / 2)
        far = still[g] & ~keys & (off >= tolerance)
        np.testing.assert_allclose(cos[near], 1.0, atol=1e-9)
        assert np.all(np.abs(cos[far] - 1.0) > 1e-9)
        inside += int(near.sum())
        beyond += int(far.sum())
    assert inside > 100 and beyond > 0
