"""A film's per-frame shifts of sliding joints follow every frame operation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aohm.io.bvh import load_bvh
from aohm.io.figure import default_skeleton

CAPTURE = Path(__file__).parents[1] / "io" / "data" / "bvh" / "six_channels_everywhere.bvh"


@pytest.fixture
def film():
    return load_bvh(CAPTURE)


def test_a_figure_without_sliding_joints_has_no_shifts():
    from aohm.model.film import Film

    sk = default_skeleton()
    f = Film.single(sk)
    assert f.shifts is None and f.load_frame(1).shifts is None
    with pytest.raises(ValueError):
        Film(sk, np.zeros((1, 3)), sk.rest_state[None], shifts=np.ones((1, len(sk), 3)))


def test_frames_keep_their_shifts_through_insert_copy_delete(film):
    n = len(film)
    marks = film.shifts.copy()
    pose = film.load_frame(3)
    assert np.array_equal(pose.shifts, marks[2])
    film.insert_frame(pose, 1)
    assert np.array_equal(film.shifts[0], marks[2]) and np.array_equal(film.shifts[1:], marks)
    film.copy_frame(4, n + 2)
    assert np.array_equal(film.shifts[-1], marks[2])
    film.delete_frames(1)
    assert np.array_equal(film.shifts[:n], marks)


def test_take_and_joined_carry_the_shifts(film):
    part = film.take([3, 0], keys=False)
    assert np.array_equal(part.shifts, film.shifts[[3, 0]]) and not part.keys.any()
    whole = film.joined(film.take(slice(0, 2)), part, film.take(slice(2, None)))
    assert len(whole) == len(film) + 2
    assert np.array_equal(whole.shifts[[2, 3]], film.shifts[[3, 0]])
    assert np.array_equal(whole.copy().shifts, whole.shifts) and whole.copy().shifts is not whole.shifts


def test_only_sliding_joints_hold_a_shift(film):
    from aohm.model.film import Film

    sk = film.skeleton
    everywhere = np.ones((len(film), len(sk), 3))
    f = Film(sk, film.roots, film.angles, shifts=everywhere)
    assert np.all(f.shifts[:, ~sk.translating] == 0) and np.all(f.shifts[:, sk.translating] == 1)


def test_poses_differ_by_their_shifts(film):
    a = film.load_frame(1)
    b = a.copy()
    b.shifts[sk_slider(film)] += 1.0
    assert a != b and a == a.copy()


def sk_slider(film):
    return int(np.flatnonzero(film.skeleton.translating)[0])


SYMMETRIC = """HIERARCHY
ROOT Root
{
 OFFSET 0 0 0
 CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
 JOINT Hips
 {
  OFFSET 0 90 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg
  {
   OFFSET 10 0 0
   CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
   End Site
   {
    OFFSET 0 -80 0
   }
  }
  JOINT RightUpLeg
  {
   OFFSET -10 0 0
   CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
   End Site
   {
    OFFSET 0 -80 0
   }
  }
 }
}
MOTION
Frames: 2
Frame Time: 0.04
0 0 0 0 0 0  0 90 0 0 0 0  10 0 0 0 0 0  -10 0 0 0 0 0
0 0 0 5 10 0  4 92 -3 10 20 30  12 1 2 15 -10 5  -9 -1 0.5 -20 5 0
"""


def test_mirroring_a_capture_mirrors_its_sliding_joints_in_the_world(tmp_path):
    """A mirrored pose's world positions are the reflection of the pose's, partners swapped."""
    from aohm.kinematics.fk import forward_pose
    from aohm.model.mirror import mirror_pose

    path = tmp_path / "sym.bvh"
    path.write_text(SYMMETRIC)
    film = load_bvh(path)
    sk = film.skeleton
    pose = film.load_frame(2)
    m = mirror_pose(sk, pose)
    a = forward_pose(sk, pose)
    b = forward_pose(sk, m)
    swap = [sk.index[n] for n in ("Root", "Hips", "RightUpLeg", "LeftUpLeg")]
    flip = np.array([-1.0, 1.0, 1.0])
    np.testing.assert_allclose(b.positions, a.positions[swap] * flip, atol=1e-9)
    ends = [sk.effector_names.index(n) for n in ("RightUpLeg.end", "LeftUpLeg.end")]
    np.testing.assert_allclose(b.effectors, a.effectors[ends] * flip, atol=1e-9)
