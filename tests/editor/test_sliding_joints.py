"""Editing a capture whose joints slide: pose edits keep how the joints
slide, the frame stores it, undo gives it back, and positioning reaches its goal with the
hips where the capture put them."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aohm.editor import commands as C
from aohm.editor.session import Session
from aohm.io.bvh import load_bvh
from aohm.kinematics.fk import forward_pose, named_positions

CAPTURE = Path(__file__).parents[1] / "io" / "data" / "bvh" / "six_channels_everywhere.bvh"


def _session(frame=3):
    s = Session(load_bvh(CAPTURE), name="six.bvh")
    s.go_to(frame)
    return s


def test_rotating_a_joint_keeps_every_shift_and_undo_restores_the_frame():
    s = _session()
    before = s.film.load_frame(3)
    h = C.History()
    h.push(C.RotateJoint(s, "Spine", "theta", 25.0))
    after = s.film.load_frame(3)
    np.testing.assert_array_equal(after.shifts, before.shifts)
    assert after.angles[s.skeleton.index["Spine"], 0] == 25.0
    h.undo()
    assert s.film.load_frame(3) == before


def test_moving_the_body_keeps_the_shifts():
    s = _session()
    before = s.film.load_frame(3)
    C.History().push(C.TranslateBody(s, by=(0, 5, 0)))
    after = s.film.load_frame(3)
    np.testing.assert_array_equal(after.shifts, before.shifts)
    np.testing.assert_allclose(after.root, before.root + [0, 5, 0])


def test_positioning_a_foot_reaches_the_goal_with_the_legs_slid():
    s = _session()
    sk = s.skeleton
    where = named_positions(sk, forward_pose(sk, s.pose))
    goal = where["RightFoot"] + np.array([2.0, 3.0, 1.0])
    C.History().push(C.PositionJoint(s, "RightFoot", goal))
    got = named_positions(sk, forward_pose(sk, s.film.load_frame(3)))["RightFoot"]
    np.testing.assert_allclose(got, goal, atol=1e-6)
    np.testing.assert_array_equal(s.film.shifts[2], load_bvh(CAPTURE).shifts[2])


def test_copied_and_interpolated_frames_carry_their_shifts():
    s = _session(1)
    film = load_bvh(CAPTURE)
    h = C.History()
    h.push(C.CopyFrames(s, 2, 3, 5))  # frames 2-3 copied after the last frame
    np.testing.assert_array_equal(s.film.shifts[4:6], film.shifts[1:3])
    s.film.keys[[1, 2]] = False  # frames 2, 3 become inbetweens of 1 and 4
    h.push(C.InterpolateRange(s, None, "linear", 1, 4))
    got = s.film.shifts[1:3]
    want = film.shifts[0] + np.array([1 / 3, 2 / 3])[:, None, None] * (film.shifts[3] - film.shifts[0])
    np.testing.assert_allclose(got, want, atol=1e-12)
