"""Two-segment reach for free, unlimited limbs (imported captures), against forward kinematics."""

from dataclasses import replace

import numpy as np
from hypothesis import given, settings, strategies as st

from aohm.io.figure import default_skeleton
from aohm.kinematics.fk import forward_pose, named_positions
from aohm.kinematics.free_limb import free_limb_ending_at
from aohm.kinematics.positioning import position_joint
from aohm.model import JointLimits, Pose, Skeleton


def free_figure() -> Skeleton:
    """The default figure with every joint made 3-DOF and unlimited, as a BVH import is."""
    sk = default_skeleton()
    specs = [replace(s, motions=("spherical", "twist"), limits=JointLimits()) for s in sk.specs]
    return Skeleton(specs)


FREE = free_figure()


def random_pose(rng) -> Pose:
    p = Pose.initial(FREE)
    p.angles = p.angles + rng.uniform(-60, 60, p.angles.shape)
    return p


def test_only_imported_style_limbs_are_free(skeleton):
    assert free_limb_ending_at(skeleton, skeleton.index["RWRIST"]) is None  # limited: the analytic reach
    limb = free_limb_ending_at(FREE, FREE.index["RWRIST"])
    assert (limb.upper, limb.middle) == (FREE.index["RSHOULDER"], FREE.index["RELBOW"])


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31), st.sampled_from(["RWRIST", "LWRIST", "RANKLE", "LANKLE"]))
def test_goals_from_poses_are_reached_and_only_the_limb_moves(seed, joint):
    rng = np.random.default_rng(seed)
    target = random_pose(rng)
    start = random_pose(rng)
    j = FREE.index[joint]
    limb = free_limb_ending_at(FREE, j)
    # the same body above the limb, so the goal is reachable by the limb alone
    above = [i for i in range(len(FREE)) if i not in (limb.upper, limb.middle)]
    target.angles[above] = start.angles[above]
    target.root = start.root
    goal = named_positions(FREE, forward_pose(FREE, target))[joint]
    before = start.copy()
    res = position_joint(FREE, start, joint, goal)
    assert res.reached and res.method == "free limb"
    assert np.linalg.norm(named_positions(FREE, forward_pose(FREE, res.pose))[joint] - goal) < 1e-6
    assert set(res.changed) <= {FREE.names[limb.upper], FREE.names[limb.middle]}
    assert start == before  # the input pose is never modified


def test_too_far_is_reported_and_the_pose_kept():
    pose = Pose.initial(FREE)
    res = position_joint(FREE, pose, "RWRIST", [-18, 300, 0])
    assert not res.reached and "too far" in res.reason and res.pose == pose


def test_a_pole_target_turns_the_elbow_towards_it():
    pose = Pose.initial(FREE)
    goal = np.array([-18.0, 120.0, 30.0])
    res = position_joint(FREE, pose, "RWRIST", goal, swivel=np.array([-80.0, 130.0, 0.0]))
    at = named_positions(FREE, forward_pose(FREE, res.pose))
    assert res.reached and np.linalg.norm(at["RWRIST"] - goal) < 1e-6
    s = at["RSHOULDER"]
    n = (goal - s) / np.linalg.norm(goal - s)
    elbow = at["RELBOW"] - s
    pole = np.array([-80.0, 130.0, 0.0]) - s
    a, b = elbow - (elbow @ n) * n, pole - (pole @ n) * n
    assert np.degrees(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))) < 1e-6


def test_a_real_capture_hand_goes_where_it_is_asked(bvh_dir):
    from aohm.io.bvh import load_bvh

    film = load_bvh(bvh_dir / "walk_23joints_xyz.bvh")
    pose = film.load_frame(10)
    at = named_positions(film.skeleton, forward_pose(film.skeleton, pose))
    goal = at["RightHand"] + [0.0, 10.0, 5.0]
    res = position_joint(film.skeleton, pose, "RightHand", goal)
    after = named_positions(film.skeleton, forward_pose(film.skeleton, res.pose))
    assert res.reached and np.linalg.norm(after["RightHand"] - goal) < 1e-6
    assert np.allclose(after["Head"], at["Head"]) and np.allclose(after["LeftHand"], at["LeftHand"])


def test_swivel_largest_is_closest_and_a_pole_may_be_a_list():
    from aohm.kinematics.free_limb import solve_free_limb
    from aohm.kinematics.reasons import GoalError
    import pytest

    pose = random_pose(np.random.default_rng(3))
    limb = free_limb_ending_at(FREE, FREE.index["RWRIST"])
    s = forward_pose(FREE, pose).positions[limb.upper]
    goal = s + [10.0, -25.0, 15.0]
    closest, _ = solve_free_limb(FREE, pose, limb, goal, "closest")
    largest, _ = solve_free_limb(FREE, pose, limb, goal, "largest")
    assert closest == largest
    pole = [-80.0, 130.0, 0.0]
    as_list, _ = solve_free_limb(FREE, pose, limb, goal, pole)
    as_array, _ = solve_free_limb(FREE, pose, limb, goal, np.array(pole))
    assert as_list == as_array and as_list != closest
    with pytest.raises(GoalError):
        solve_free_limb(FREE, pose, limb, goal, "widest")


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from(["LWRIST", "RWRIST", "LANKLE", "RANKLE"]))
def test_a_free_limbs_swivel_circle_holds_the_middle_joint_at_every_swivel(seed, joint):
    """Every point of the circle is where the middle joint can be with the end where it is:
    upper-segment length from the upper joint and lower-segment length from the end."""
    from aohm.kinematics.free_limb import free_swivel_circle

    sk = FREE
    pose = random_pose(np.random.default_rng(seed))
    j = sk.joint_index(joint)
    circle = free_swivel_circle(sk, pose, j)
    limb = free_limb_ending_at(sk, j)
    pos = forward_pose(sk, pose).positions
    if circle is None:  # a straight limb has no circle
        return
    pts = circle.points(np.linspace(-np.pi, np.pi, 37))
    l1 = np.linalg.norm(pos[limb.middle] - pos[limb.upper])
    l2 = np.linalg.norm(pos[limb.end] - pos[limb.middle])
    assert np.allclose(np.linalg.norm(pts - pos[limb.upper], axis=1), l1, atol=1e-6)
    assert np.allclose(np.linalg.norm(pts - pos[limb.end], axis=1), l2, atol=1e-6)
    assert np.allclose(circle.points(circle.current), pos[limb.middle], atol=1e-6)
    assert circle.feasible == [(-np.pi, np.pi)] and circle.blocked == []
