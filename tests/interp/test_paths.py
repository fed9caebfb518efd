"""Algorithmic paths (thesis section 3.2.3): Hermite segments through control points, reach."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.errors import AohmError, UnknownJoint
from aohm.interp import InterpolationError, JointPath, inbetween
from aohm.interp import hermite
from aohm.kinematics.fk import forward
from aohm.model.pose import limit_mask

from .helpers import key_film


def _step(skeleton):
    """Two keys: standing, then the left leg forward (hip flexed, knee slightly bent)."""
    a = np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)).copy()
    hip = skeleton.index["LHIP"]
    a[1, hip] = skeleton.rest_state[hip] + [-15.0, 0.0, 0.0]
    a[1, skeleton.index["LKNEE"], 0] = 15.0
    film = key_film(skeleton, a)
    assert limit_mask(skeleton, film.angles).all()
    ankle = forward(skeleton, film.roots, film.angles).positions[:, skeleton.index["LANKLE"]]
    return film, ankle


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 4), st.integers(0, 2**31))
def test_the_path_passes_every_control_point_with_its_tangent(count, seed):
    rng = np.random.default_rng(seed)
    first, last = rng.uniform(-50, 50, 3), rng.uniform(-50, 50, 3)
    path = JointPath("LANKLE", 1, rng.uniform(-50, 50, (count, 3)), rng.uniform(-80, 80, (count + 2, 3)))
    cp = path.control_points(first, last)
    s = np.arange(count + 2) / (count + 1)
    np.testing.assert_allclose(path.at(first, last, s), cp, atol=1e-9)
    for i in range(count + 1):  # each segment, both ends
        a, b, ta, tb = cp[i], cp[i + 1], path.tangents[i], path.tangents[i + 1]
        np.testing.assert_allclose(hermite.derivative(a, b, ta, tb, 0.0), ta, atol=1e-9)
        np.testing.assert_allclose(hermite.derivative(a, b, ta, tb, 1.0), tb, atol=1e-9)
        h = 1e-6  # and by finite differences on the path
        seg = 1.0 / (count + 1)
        fd = (path.at(first, last, [i * seg + h * seg]) - path.at(first, last, [i * seg]))[0] / h
        np.testing.assert_allclose(fd, ta, atol=1e-3 * (1 + np.abs(ta).max()))


def test_the_ankle_follows_its_path_wherever_reachable(skeleton):
    film, ankle = _step(skeleton)
    mid = (ankle[0] + ankle[1]) / 2 + [0.0, 6.0, 0.0]  # the foot lifts on the way
    d = ankle[1] - ankle[0]
    path = JointPath("LANKLE", 1, mid[None], [d + [0, 8, 0], d, d - [0, 8, 0]])
    n = 20
    out, report = inbetween(film, n, paths={"LANKLE": path})
    got = forward(skeleton, out.roots, out.angles).positions[:, skeleton.index["LANKLE"]]
    want = path.at(ankle[0], ankle[1], np.arange(n + 2) / (n + 1))
    reached = np.setdiff1d(np.arange(1, n + 1), np.array(report.unreachable_path_frames, int) - 1)
    assert len(reached) >= n - 2  # the step is within the leg's reach
    assert np.abs(got[reached] - want[reached]).max() < 1e-6
    assert limit_mask(skeleton, out.angles).all()
    # the stage 1 path of the ankle (joint angles interpolated) is well off the animator's curve
    plain, _ = inbetween(film, n)
    off = forward(skeleton, plain.roots, plain.angles).positions[:, skeleton.index["LANKLE"]]
    assert np.abs(off[1:-1] - want[1:-1]).max() > 3.0


def test_frames_where_the_path_is_out_of_reach_are_reported_and_keep_stage_1(skeleton):
    film, ankle = _step(skeleton)
    far = (ankle[0] + ankle[1]) / 2 + [0.0, -60.0, 0.0]  # 60 cm below the floor
    path = JointPath("LANKLE", 1, far[None], np.zeros((3, 3)))
    n = 10
    out, report = inbetween(film, n, paths={"LANKLE": path})
    plain, _ = inbetween(film, n)
    missed = np.array(report.unreachable_path_frames) - 1
    assert len(missed) > 0 and set(missed) <= set(range(1, n + 1))
    np.testing.assert_array_equal(out.angles[missed], plain.angles[missed])


@pytest.mark.parametrize(
    "paths, error, words",
    [
        ({"LTOE": JointPath("LTOE", 1, [], np.zeros((2, 3)))}, UnknownJoint, "LTOE"),
        ({"LKNEE": JointPath("LKNEE", 1, [], np.zeros((2, 3)))}, InterpolationError, "two-segment limb"),
        ({"LANKLE": JointPath("LANKLE", 2, [], np.zeros((2, 3)))}, InterpolationError, "not a key-frame followed"),
        ({"LANKLE": JointPath("LANKLE", 1, [], np.zeros((2, 3)), end=5)}, InterpolationError, "is 2, not 5"),
        ({"LANKLE": JointPath("RANKLE", 1, [], np.zeros((2, 3)))}, InterpolationError, "holds a path for RANKLE"),
    ],
)
def test_bad_paths_are_refused_before_anything_is_computed(skeleton, paths, error, words):
    film, _ = _step(skeleton)
    with pytest.raises(error, match=words) as e:
        inbetween(film, 4, paths=paths)
    assert isinstance(e.value, AohmError)


def test_a_path_needs_a_tangent_at_every_point():
    with pytest.raises(InterpolationError, match="need 3 tangents"):
        JointPath("LANKLE", 1, [[0, 0, 0]], np.zeros((2, 3)))
    with pytest.raises(InterpolationError, match="finite"):
        JointPath("LANKLE", 1, [[0, np.nan, 0]], np.zeros((3, 3)))
