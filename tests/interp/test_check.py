"""The motion lint (``aohm.interp.check``) on films made to fail each of its checks."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.interp.check import KINDS, check_film, summary
from aohm.interp.contacts import contacts
from aohm.interp.stage_two import reach_limb
from aohm.kinematics.fk import forward
from aohm.model.film import Film


def _still(sk, n=11):
    """n frames of the standing figure, keys at both ends: clean."""
    roots = np.broadcast_to(sk.rest_root(), (n, 3)).copy()
    angles = np.broadcast_to(sk.rest_state, (n, len(sk), 3)).copy()
    keys = np.zeros(n, bool)
    keys[[0, -1]] = True
    return Film(sk, roots, angles, keys)


def _kinds(film, **kw):
    return {f.kind for g in check_film(film, **kw).gaps for f in g.flags}


def test_a_still_film_is_clean(skeleton):
    report = check_film(_still(skeleton))
    assert report.clean and report.flagged_frames == []
    assert summary(report) == ["clean: 1 gap checked, nothing flagged"]


def test_a_state_outside_its_limits_is_flagged(skeleton):
    film = _still(skeleton)
    film.angles[5, skeleton.index["RELBOW"], 0] = 170.0  # the elbow bends to 145° at most
    report = check_film(film)
    flag = next(f for g in report.gaps for f in g.flags if f.kind == "limit")
    assert flag.frames == [6] and "RELBOW" in flag.what


def test_a_held_foot_that_slides_is_flagged(skeleton):
    film = _still(skeleton)
    film.roots[3:8, 2] += 3.0  # the body (and the feet) 3 cm forward
    kinds = _kinds(film)
    assert "slide" in kinds
    slides = [f for g in check_film(film).gaps for f in g.flags if f.kind == "slide"]
    assert {f.what for f in slides} >= {"left foot", "right foot"}
    assert all(f.value == pytest.approx(3.0) and f.frames == [4, 5, 6, 7, 8] for f in slides)


def test_feet_under_the_floor_and_floating_are_flagged(skeleton):
    film = _still(skeleton)
    film.roots[4, 1] -= 5.0
    film.roots[7, 1] += 5.0
    report = check_film(film)
    flags = {f.kind: f for g in report.gaps for f in g.flags}
    assert flags["floor"].frames == [5] and flags["floor"].value == pytest.approx(5.0)
    assert flags["float"].frames == [8] and flags["float"].value == pytest.approx(5.0)
    # another floor height: the same film is judged against it; no floor, no such flags
    assert "floor" not in _kinds(film, floor=None) and "float" not in _kinds(film, floor=None)
    assert "float" in _kinds(film, floor=-10.0) or "floor" not in _kinds(film, floor=-10.0)


def test_crossed_legs_are_flagged(skeleton):
    film = _still(skeleton)
    left = next(c for c in contacts(skeleton) if c.name == "left foot")
    p = forward(skeleton, film.roots[5], film.angles[5]).positions
    goal = p[left.limb.end] + [-25.0, 5.0, 10.0]  # the left ankle to the figure's right
    angles = film.angles[5:6].copy()
    reach_limb(skeleton, film.roots[5:6], angles, np.arange(1), left.limb, goal[None])
    film.angles[5] = angles[0]
    assert (
        forward(skeleton, film.roots[5], film.angles[5]).positions[left.limb.end, 0]
        < forward(skeleton, film.roots[5], film.angles[5]).positions[skeleton.index["RANKLE"], 0]
    )
    report = check_film(film)
    cross = next(f for g in report.gaps for f in g.flags if f.kind == "cross")
    assert cross.frames == [6]


def test_drift_between_identical_keys_is_flagged(skeleton):
    film = _still(skeleton)
    film.angles[2:9, skeleton.index["NECK"], 0] = 10.0  # the head nods and comes back
    drift = next(f for g in check_film(film).gaps for f in g.flags if f.kind == "drift")
    assert drift.frames == list(range(3, 10)) and drift.value > 0.5


def test_a_pop_is_flagged_and_smooth_motion_is_not(skeleton):
    film = _still(skeleton)
    e = skeleton.index["RELBOW"]
    film.angles[:, e, 0] = np.linspace(0.0, 100.0, len(film))  # an even bend: no flag
    assert check_film(film).clean
    film.angles[6, e, 0] += 30.0  # one frame jumps ahead and back
    spike = next(f for g in check_film(film).gaps for f in g.flags if f.kind == "spike")
    assert 6 in spike.frames or 7 in spike.frames
    assert "RELBOW" in spike.what


def test_every_kind_is_one_the_json_shape_names(skeleton):
    film = _still(skeleton)
    film.roots[4, 1] -= 5.0
    d = check_film(film).as_dict()
    assert d["clean"] is False
    for g in d["gaps"]:
        assert len(g["keys"]) == 2
        for f in g["flags"]:
            assert f["kind"] in KINDS and set(f) >= {"kind", "frames", "value", "unit"}
