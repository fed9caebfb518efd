"""Overlay shapes: grid, cursor, onion skin, motion path and the swivel circle's arcs."""

import numpy as np
import pytest

from aohm.model.pose import Pose
from aohm.render.overlays import cursor_lines, ground_grid, motion_path, onion_frames, swivel_lines, feasible_mask
from aohm.render.theme import DARK


def test_ground_grid_lies_on_the_ground():
    seg, col = ground_grid(DARK, extent=100, step=25)
    assert np.allclose(seg[..., 1], 0)
    assert len(seg) == 2 * 9 and col.shape == (18, 4)


@pytest.mark.parametrize("plane,axis", [("xy", 2), ("yz", 0), ("zx", 1)])
def test_cursor_square_is_in_the_active_plane(plane, axis):
    p = np.array([10.0, 120.0, -5.0])
    seg, col = cursor_lines(DARK, p, plane, size=20)
    square = seg[3:]
    assert np.allclose(square[..., axis], p[axis])
    cross = seg[:3]
    assert np.allclose(cross.mean(axis=1), p)  # the cross is centred on the cursor


def test_onion_frames_fade_with_distance_and_stay_in_the_film():
    idx, alpha = onion_frames(10, 2, before=3, after=3)
    assert list(idx) == [0, 2, 3, 4]
    assert alpha[1] > alpha[2] > alpha[3]
    idx, _ = onion_frames(10, 10, 3, 3)
    assert list(idx) == [6, 7, 8]


def test_motion_path_has_a_dot_per_frame_bigger_at_keys():
    pts = np.arange(15.0).reshape(5, 3)
    keys = np.array([1, 0, 0, 0, 1], bool)
    seg, col, dots, dcol, size = motion_path(pts, keys, DARK)
    assert len(seg) == 4 and np.allclose(seg[:, 1], pts[1:])
    assert len(dots) == 5 and size[0] > size[1]


def test_a_dense_capture_path_gets_thinned_plain_dots():
    pts = np.random.default_rng(0).normal(size=(1000, 3))
    seg, col, dots, dcol, size = motion_path(pts, np.ones(1000, bool), DARK)
    assert len(seg) == 999  # the polyline keeps every frame
    assert 100 <= len(dots) <= 120 and (size == size[0]).all()
    assert np.allclose(dots[1], pts[9])  # every 9th frame


class _Circle:
    def __init__(self, feasible):
        self.centre = np.array([0.0, 100.0, 0.0])
        self.axis = np.array([0.0, 0.0, 1.0])
        self.radius = 10.0
        self.feasible = feasible

    def points(self, a):
        a = np.asarray(a)[..., None]
        return self.centre + self.radius * (np.cos(a) * [1, 0, 0] + np.sin(a) * [0, 1, 0])


@pytest.mark.parametrize("intervals", [[(-0.5, 1.0)], [(2.5, -2.5)], [(-np.pi, np.pi)], [], [(0.1, 0.2), (1, 2)]])
def test_feasible_mask_agrees_with_interval_membership(intervals):
    a = np.linspace(-np.pi, np.pi, 721)
    mask = feasible_mask(_Circle(intervals), a)
    expect = np.zeros_like(a, bool)
    for lo, hi in intervals:  # by hand: unwrap the interval to start at lo
        span = (hi - lo) % (2 * np.pi) if hi - lo < 2 * np.pi - 1e-12 else 2 * np.pi
        expect |= ((a - lo) % (2 * np.pi)) <= span + 1e-12
    assert (mask == expect).all()


def test_swivel_circle_arcs_are_coloured_feasible_and_blocked():
    seg, col = swivel_lines(_Circle([(0.0, np.pi / 2)]), DARK, samples=360)
    arc, spokes = seg[:360], seg[360:]
    mid = np.arctan2(arc.mean(1)[:, 1] - 100, arc.mean(1)[:, 0])
    green = np.all(np.isclose(col[:360], DARK.feasible), axis=1)
    assert green[(mid > 0.05) & (mid < np.pi / 2 - 0.05)].all()
    assert not green[(mid < -0.05) | (mid > np.pi / 2 + 0.05)].any()
    assert len(spokes) == 2  # one to each end of the feasible arc
    assert np.allclose(np.linalg.norm(arc - [0, 100, 0], axis=-1), 10)


def test_the_real_swivel_circle_draws(skeleton):
    from aohm.kinematics import reach

    from aohm.kinematics.fk import forward_pose

    pose = Pose.initial(skeleton)
    pos = forward_pose(skeleton, pose).positions
    sh = pos[skeleton.index["RSHOULDER"]]
    goal = sh + [0.0, -20.0, 30.0]
    circle = reach.swivel_circle(skeleton, pose, "RWRIST", goal)
    seg, col = swivel_lines(circle, DARK)
    assert np.isfinite(seg).all()
    ok = feasible_mask(circle, np.linspace(-np.pi, np.pi, 361))
    assert ok.any() == bool(circle.feasible)


def test_the_balance_overlay_is_a_ball_a_plumb_line_and_the_support_on_the_floor():
    from aohm.render.overlays import BALANCE_IN, BALANCE_OUT, SUPPORT, balance_lines

    square = np.array([[-10.0, -5.0], [10.0, -5.0], [10.0, 15.0], [-10.0, 15.0]])
    seg, col = balance_lines([1.0, 95.0, 2.0], square, -3.0, radius=4.0, rings=12)
    ball = col[:, 0] == BALANCE_IN[0]
    assert ball.sum() == 3 * 12 + 1 + 2  # three rings, the plumb line, a cross
    d = np.linalg.norm(seg[:36] - np.array([1.0, 95.0, 2.0]), axis=-1)
    assert np.allclose(d, 4.0, atol=1e-4)
    plumb = seg[36]
    assert np.allclose(plumb[0], [1.0, 95.0, 2.0]) and plumb[1][1] < 1.0
    support = np.all(np.isclose(col, SUPPORT), axis=1)
    assert support.sum() == 4 and np.allclose(seg[support][..., 1], 0.2)  # a closed square on the floor
    _, out = balance_lines([1.0, 95.0, 2.0], square, 6.0)
    assert np.isclose(out[0], BALANCE_OUT).all()
    _, near = balance_lines([1.0, 95.0, 2.0], square, 1.5, margin=2.0)  # within the check's margin
    assert np.isclose(near[0], BALANCE_IN).all()
    _, far = balance_lines([1.0, 95.0, 2.0], square, 2.5, margin=2.0)
    assert np.isclose(far[0], BALANCE_OUT).all()
    _, none = balance_lines([1.0, 95.0, 2.0], np.zeros((0, 2)), float("nan"), margin=2.0)
    assert np.isclose(none, BALANCE_OUT).all()  # no support: red, nothing on the floor
