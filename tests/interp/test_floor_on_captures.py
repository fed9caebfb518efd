"""Stage 2's floor rule on a capture's legs (free 3-axis ankles, the toe end not on the ankle's
limit-frame z): a swing toe under the floor is turned up about the ankle in the vertical plane
of the foot, by just the angle that brings it up — not spun about by the default figure's
segment-direction turn (which moved the walk's toe 5.8 cm to lift it 0.2 cm)."""

from __future__ import annotations

import numpy as np

from aohm.interp import inbetween
from aohm.interp.legs import legs
from aohm.kinematics.fk import forward

from .helpers import walk_keyed_every


def test_a_capture_toe_under_the_floor_is_turned_up_about_the_ankle_by_its_elevation_only(bvh_dir):
    film = walk_keyed_every(bvh_dir, 2)
    sk = film.skeleton
    plain, _ = inbetween(film, None, stage2=False)
    floored, report = inbetween(film, None)
    lifted = np.array(report.lifted_frames, int) - 1
    assert len(lifted)  # the capture's toes dip under y = 0 between keys
    a, b = (forward(sk, f.roots, f.angles) for f in (plain, floored))
    checked = 0
    for leg in legs(sk):
        ankle0, ankle1 = a.positions[lifted, leg.end], b.positions[lifted, leg.end]
        turned = np.linalg.norm(ankle1 - ankle0, axis=-1) < 1e-9  # not lifted by the leg
        v0 = a.effectors[lifted, leg.effector] - ankle0
        v1 = b.effectors[lifted, leg.effector] - ankle1
        moved = turned & (np.linalg.norm(v1 - v0, axis=-1) > 1e-9)
        v0, v1 = v0[moved], v1[moved]
        length = np.linalg.norm(v0, axis=-1)
        np.testing.assert_allclose(np.linalg.norm(v1, axis=-1), length, rtol=1e-9)
        assert np.all(v1[:, 1] > v0[:, 1])  # the toe comes up
        # heading kept: the turn is in the vertical plane, as large as the change of elevation
        elevation = lambda v: np.arcsin(np.clip(v[:, 1] / length, -1, 1))
        turn = np.arccos(np.clip(np.sum(v0 * v1, axis=-1) / length**2, -1, 1))
        np.testing.assert_allclose(turn, elevation(v1) - elevation(v0), atol=1e-6)
        checked += len(v0)
    assert checked


def test_a_capture_foot_held_where_stage_1_already_holds_it_keeps_stage_1s_roll(bvh_dir):
    # The walk's keys every 6 frames: a foot within 1 cm of itself at both keys is held on the
    # line between its key positions. Where stage 1's own foot end is already within half a cm
    # of that line, the ankle is put on the sphere about the contact on stage 1's own ray from
    # it (the captured roll), not on an even slerp between the keys' directions, which bent
    # the straight knee by up to 1.7 cm for a 0.2 cm ankle change.
    film = walk_keyed_every(bvh_dir, 6)
    sk = film.skeleton
    plain, _ = inbetween(film, None, stage2=False)
    held, _ = inbetween(film, None)
    a, b = (forward(sk, f.roots, f.angles) for f in (plain, held))
    keys = film.keys
    at = np.flatnonzero(keys)
    gap = np.cumsum(keys) - 1
    u = (np.arange(len(film)) - at[np.minimum(gap, len(at) - 2)]) / np.diff(at)[np.minimum(gap, len(at) - 2)]
    g = np.minimum(gap, len(at) - 2)
    checked = 0
    for leg in legs(sk):
        end = a.effectors[:, leg.effector]
        still = np.linalg.norm(end[at[1:]] - end[at[:-1]], axis=-1) <= 1.0  # (G,) held
        line = end[at[g]] + u[:, None] * (end[at[g + 1]] - end[at[g]])
        rows = np.flatnonzero(still[g] & ~keys & (np.linalg.norm(end - line, axis=-1) < 0.5))
        own = a.positions[rows, leg.end] - line[rows]
        put = b.positions[rows, leg.end] - line[rows]
        cos = np.sum(own * put, axis=-1) / (np.linalg.norm(own, axis=-1) * np.linalg.norm(put, axis=-1))
        np.testing.assert_allclose(cos, 1.0, atol=1e-9)
        checked += len(rows)
    assert checked > 100
