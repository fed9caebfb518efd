"""The positioning dispatcher: which method each joint gets, and what a result promises."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.errors import AohmError, UnknownJoint, Unreachable
from aohm.io.figure import build_skeleton
from aohm.kinematics import reach
from aohm.kinematics.fk import forward_pose, named_positions
from aohm.kinematics.positioning import GoalError, PositionResult, position_joint, position_many
from aohm.model.pose import Pose, limit_mask


def where(sk, pose, name):
    return named_positions(sk, forward_pose(sk, pose))[name]


@pytest.fixture
def pose(skeleton):
    return Pose.initial(skeleton)


def test_root_and_torso_joints_translate_the_body(skeleton, pose):
    for name in ["WAIST", "UPPERTORSO", "LHIP"]:
        goal = where(skeleton, pose, name) + [3.0, -2.0, 5.0]
        r = position_joint(skeleton, pose, name, goal)
        assert r.status == "reached" and r.method == "translate"
        assert np.allclose(r.achieved, goal, atol=1e-12) and r.distance < 1e-9
        assert np.array_equal(r.pose.angles, pose.angles) and r.changed == {}
        assert np.allclose(r.pose.root, pose.root + [3.0, -2.0, 5.0])


@settings(max_examples=15, deadline=None)
@given(st.floats(20, 120), st.floats(-180, 180))
def test_elbow_on_its_sphere_solves_the_shoulder_direction(skeleton, theta, phi):
    pose = Pose.initial(skeleton)
    i = skeleton.index["RSHOULDER"]
    lim = skeleton.limits[i]
    state = np.array([theta, phi, 10.0])
    if not lim.inside(state):
        return
    target = pose.copy()
    target.angles[i] = state
    goal = where(skeleton, target, "RELBOW")
    r = position_joint(skeleton, pose, "RELBOW", goal)
    assert r.status == "reached" and r.method == "sphere"
    assert r.distance < 1e-9
    assert set(r.changed) == {"RSHOULDER"}
    assert r.changed["RSHOULDER"][2] == pose.angles[i, 2]  # the twist is kept
    assert limit_mask(skeleton, r.pose.angles[None]).all()


def test_off_sphere_goals_are_reported_or_projected(skeleton, pose):
    sh = where(skeleton, pose, "RSHOULDER")
    goal = sh + np.array([0.0, -0.6, 0.8]) * 40.0  # 9 cm beyond the 31 cm upper arm
    r = position_joint(skeleton, pose, "RELBOW", goal)
    assert r.status == "unreachable" and "off the sphere by 9 cm" in r.reason
    assert r.pose == pose
    p = position_joint(skeleton, pose, "RELBOW", goal, project=True)
    assert p.status == "reached"
    assert np.allclose(p.achieved, sh + np.array([0.0, -0.6, 0.8]) * 31.0, atol=1e-9)
    assert p.distance == pytest.approx(9.0)


def test_wrist_goal_uses_the_reach_and_keeps_the_pose_input(skeleton, pose):
    before = pose.copy()
    goal = where(skeleton, pose, "RSHOULDER") + [-5, -20, 30]
    r = position_joint(skeleton, pose, "RWRIST", goal)
    assert isinstance(r, PositionResult)
    assert r.status == "reached" and r.method == "reach" and r.reason is None
    assert r.distance < 1e-6 and np.allclose(r.achieved, goal, atol=1e-6)
    assert set(r.changed) == {"RSHOULDER", "RELBOW"}
    assert r.intervals and all(s <= e for s, e in r.intervals)
    assert pose == before  # never modified
    r.raise_if_unreachable()


def test_unreachable_leaves_the_pose_and_raises_with_the_distance(skeleton, pose):
    before = pose.copy()
    goal = where(skeleton, pose, "RSHOULDER") + [0, 0, 80.0]
    r = position_joint(skeleton, pose, "RWRIST", goal)
    assert r.status == "unreachable" and r.reason.startswith("too far by 23 cm")
    assert r.pose == before and r.changed == {}
    assert r.distance == pytest.approx(np.linalg.norm(where(skeleton, pose, "RWRIST") - goal))
    with pytest.raises(Unreachable) as e:
        r.raise_if_unreachable()
    assert e.value.distance == pytest.approx(r.distance) and e.value.exit_code == 3
    assert pose == before


def test_best_effort_reaches_as_far_as_the_limits_allow(skeleton, pose):
    sh = where(skeleton, pose, "RSHOULDER")
    goal = sh + np.array([0, 0.2, 1.0]) / np.linalg.norm([0, 0.2, 1.0]) * 80.0
    r = position_joint(skeleton, pose, "RWRIST", goal, best_effort=True)
    assert r.status == "unreachable"
    assert limit_mask(skeleton, r.pose.angles[None]).all()
    assert r.distance == pytest.approx(80.0 - 57.0, abs=1e-6)  # stretched straight at it
    # no swivel inside the limits: still a legal pose, nearer than where it started
    behind = sh + 40 * np.array([0.3, 0.0, -1.0]) / np.linalg.norm([0.3, 0.0, -1.0])
    r = position_joint(skeleton, pose, "RWRIST", behind, best_effort=True)
    assert r.status == "unreachable" and "no swivel" in r.reason
    assert limit_mask(skeleton, r.pose.angles[None]).all()
    assert r.distance < np.linalg.norm(where(skeleton, pose, "RWRIST") - behind)
    # about as near as the nearest of 50 000 random in-limit arm poses
    rng = np.random.default_rng(5)
    limb = reach.limb_of(skeleton, "RWRIST")
    lim = skeleton.limits[limb.upper]
    s = np.column_stack([rng.uniform(0, 180, 200000), rng.uniform(-180, 180, 200000), rng.uniform(-180, 180, 200000)])
    s = s[lim.inside(s)][:50000]
    angles = np.repeat(pose.angles[None], len(s), axis=0)
    angles[:, limb.upper] = s
    angles[:, limb.middle, 0] = rng.uniform(0, 145, len(s))
    from aohm.kinematics.fk import forward

    ends = forward(skeleton, np.repeat(pose.root[None], len(s), axis=0), angles).positions[:, limb.end]
    assert r.distance <= np.min(np.linalg.norm(ends - behind, axis=1)) + 0.5


def test_swivel_options_are_passed_through(skeleton, pose):
    goal = where(skeleton, pose, "LSHOULDER") + [5, -20, 30]
    c = reach.swivel_circle(skeleton, pose, "LWRIST", goal)
    iv = c.feasible[0]
    mid = (iv[0] + iv[1]) / 2
    r = position_joint(skeleton, pose, "LWRIST", goal, swivel=float(np.degrees(mid)))
    assert r.swivel == pytest.approx(mid)
    r = position_joint(skeleton, pose, "LWRIST", goal, swivel=c.points(mid) + 30 * (c.points(mid) - c.centre))
    assert r.swivel == pytest.approx(mid, abs=1e-9)
    with pytest.raises(GoalError):
        position_joint(skeleton, pose, "LWRIST", goal, swivel="nearest")


def test_bad_input_is_a_clear_error(skeleton, pose):
    before = pose.copy()
    with pytest.raises(UnknownJoint, match="RWIRST"):
        position_joint(skeleton, pose, "RWIRST", [0, 0, 0])
    for bad in ([np.nan, 0, 0], [0, np.inf, 0], [1, 2], "here"):
        with pytest.raises(GoalError):
            position_joint(skeleton, pose, "RWRIST", bad)
    with pytest.raises(UnknownJoint):
        position_joint(skeleton, pose, "RWRIST", [0, 100, 0], keep=("LFOOT",))
    assert issubclass(GoalError, AohmError)
    assert pose == before


def test_keep_both_feet_while_moving_a_wrist(skeleton, pose):
    feet = {n: where(skeleton, pose, n) for n in ("LANKLE", "RANKLE")}
    # within the arm's reach the arm alone moves: the feet stay by themselves
    goal = where(skeleton, pose, "RWRIST") + [10.0, 30.0, 10.0]
    r = position_joint(skeleton, pose, "RWRIST", goal, keep=("LANKLE", "RANKLE"))
    assert r.status == "reached" and r.method == "reach"
    assert set(r.changed) == {"RSHOULDER", "RELBOW"}
    # beyond it the body must lean, with both feet held where they are
    goal = where(skeleton, pose, "RSHOULDER") + [0.0, 0.0, 62.0]
    assert position_joint(skeleton, pose, "RWRIST", goal).status == "unreachable"
    r = position_joint(skeleton, pose, "RWRIST", goal, keep=("LANKLE", "RANKLE"))
    assert r.status == "reached" and r.method == "dls", r.reason
    assert r.distance < 1e-5
    for n, p in feet.items():
        assert np.linalg.norm(where(skeleton, r.pose, n) - p) < 1e-5
    assert limit_mask(skeleton, r.pose.angles[None]).all()


def test_an_end_effector_goal_goes_to_least_squares(skeleton, pose):
    goal = where(skeleton, pose, "RWRIST.end") + [0.0, 10.0, 5.0]
    r = position_joint(skeleton, pose, "RWRIST.end", goal)
    assert r.status == "reached" and r.method == "dls" and r.distance < 1e-5
    assert limit_mask(skeleton, r.pose.angles[None]).all()


def test_position_many_reaches_both_wrists(skeleton, pose):
    goals = {
        "RWRIST": where(skeleton, pose, "RWRIST") + [0, 20, 20],
        "LWRIST": where(skeleton, pose, "LWRIST") + [0, 20, 20],
    }
    r = position_many(skeleton, pose, goals)
    assert r.status == "reached"
    for n, g in goals.items():
        assert np.linalg.norm(where(skeleton, r.pose, n) - g) < 1e-6
    with pytest.raises(GoalError):
        position_many(skeleton, pose, {})
    with pytest.raises(GoalError):
        position_many(skeleton, pose, goals, weights={"NECK": 2.0})


def test_position_many_honours_weights_when_goals_conflict(skeleton, pose):
    # the elbow and the wrist pulled apart further than the forearm: the heavier one wins
    el, wr = where(skeleton, pose, "RELBOW"), where(skeleton, pose, "RWRIST")
    goals = {"RELBOW": el + [0, 0, 8.0], "RWRIST": wr + [0, 0, -8.0]}
    heavy_wrist = position_many(skeleton, pose, goals, weights={"RWRIST": 10.0})
    heavy_elbow = position_many(skeleton, pose, goals, weights={"RELBOW": 10.0})
    for r in (heavy_wrist, heavy_elbow):
        assert r.status == "unreachable" and r.pose == pose  # not all met: the input is kept
    # the least-squares compromise itself, from the DLS solver
    from aohm.kinematics.dls import solve_dls

    a = solve_dls(skeleton, pose, goals, {"RWRIST": 10.0})
    b = solve_dls(skeleton, pose, goals, {"RELBOW": 10.0})
    assert a.distances["RWRIST"] < b.distances["RWRIST"]
    assert b.distances["RELBOW"] < a.distances["RELBOW"]


def test_reach_intervals_are_the_solvers_found_on_first_use(skeleton, pose):
    """A reach result's swivel intervals equal the batched solver's for the same goal (they are
    only worked out when read), and can be replaced like any field."""
    limb = reach.limb_of(skeleton, "RWRIST")
    for offset in ([-5, -20, 30], [-15, -15, 6], [10, -30, -25]):  # one interval, two, none
        goal = where(skeleton, pose, "RSHOULDER") + offset
        r = position_joint(skeleton, pose, "RWRIST", goal)
        batch = reach.solve(
            skeleton, limb, np.stack([pose.root] * 2), np.stack([pose.angles] * 2), np.stack([goal] * 2)
        )
        expect = reach.intervals(batch, 0)
        assert len(r.intervals) == len(expect)
        assert np.allclose(np.reshape(r.intervals, (-1, 2)), np.reshape(expect, (-1, 2)), atol=1e-9)
        assert r.intervals is r.intervals  # worked out once
    r.intervals = []
    assert r.intervals == []


RANGE_ARM = """AOHM-FIGURE 1
joint TORSO parent -
    at      0 0 0
    motion  twist
    pole    0 1 0
    zero    0 0 1
    axis    SHOULDER
joint SHOULDER parent TORSO
    at      0 40 0
    motion  spherical twist
    pole    0 0 1
    zero    0 1 0
    theta   20 125
    phi     100 260
    psi     -60 75
joint ELBOW parent SHOULDER
    at      0 10 0
    motion  flexion twist
    pole    0 -1 0
    zero    0 0 1
    theta   0 150
    psi     -80 80
    tip     0 -22 0
"""


@settings(max_examples=15, deadline=None)
@given(st.floats(30, 110), st.floats(105, 255))
def test_sphere_positioning_writes_phi_on_its_ranges_branch(theta, phi):
    """A shoulder φ range [100°, 260°]: an elbow placed behind the x axis gets φ = 190°, not
    -170°, as the reach writes it."""
    sk = build_skeleton(RANGE_ARM, "range-arm.file")
    pose = Pose.initial(sk)
    i = sk.index["SHOULDER"]
    target = pose.copy()
    target.angles[i, :2] = theta, phi
    r = position_joint(sk, pose, "ELBOW", where(sk, target, "ELBOW"))
    assert r.status == "reached" and r.method == "sphere"
    assert r.pose.angles[i, 1] == pytest.approx(phi, abs=1e-7)


def test_the_limb_sample_does_not_keep_a_skeleton_alive(pose):
    import gc
    import weakref

    from aohm import DATA_DIR
    from aohm.io.figure import load_skeleton
    from aohm.kinematics import positioning

    sk = load_skeleton(DATA_DIR / "joint.file")  # not the shared default figure
    limb = reach.limb_of(sk, "RWRIST")
    assert len(positioning._limb_sample(sk, limb)) > 0
    ref = weakref.ref(sk)
    del sk, limb
    gc.collect()
    assert ref() is None


@settings(max_examples=40, deadline=None)
@given(st.floats(-90, 90), st.floats(40, 220), st.floats(-60, 60))
def test_a_quick_best_effort_is_a_legal_pose_no_farther_than_the_start_and_the_full_solve_is_no_worse(
    skeleton, x, y, z
):
    """The drag's live preview (quick) skips the least-squares polish: still inside the limits,
    never farther from the goal than the pose it started from, and the full best effort made
    on release gets at least as near."""
    pose = Pose.initial(skeleton)
    goal = np.array([x, y, z])
    quick = position_joint(skeleton, pose, "RWRIST", goal, best_effort=True, quick=True)
    full = position_joint(skeleton, pose, "RWRIST", goal, best_effort=True)
    assert limit_mask(skeleton, quick.pose.angles[None]).all()
    assert quick.status == full.status
    start = np.linalg.norm(where(skeleton, pose, "RWRIST") - goal)
    assert quick.distance <= start + 1e-9
    assert np.linalg.norm(where(skeleton, quick.pose, "RWRIST") - goal) == pytest.approx(quick.distance, abs=1e-9)
    assert full.distance <= quick.distance + 1e-6


def test_a_wrist_below_a_sliding_torso_is_reached_with_the_torso_where_it_slid():
    """A figure whose upper torso slides (motion 'translation', as a capture's position
    channels make it): the analytic reach assumes fixed offsets, so positioning takes least
    squares on the figure's own kinematics; the goal is reached within the limits and the
    shift stays as it was."""
    from aohm import DATA_DIR

    text = (DATA_DIR / "joint.file").read_text()
    text = text.replace(
        "joint UPPERTORSO parent WAIST\n    at        0 118 0\n    motion    spherical twist",
        "joint UPPERTORSO parent WAIST\n    at        0 118 0\n    motion    spherical twist translation",
    )
    sk = build_skeleton(text, "sliding/joint.file")
    assert sk.translating[sk.index["UPPERTORSO"]]
    pose = Pose.initial(sk)
    pose.shifts = np.zeros((len(sk), 3))
    pose.shifts[sk.index["UPPERTORSO"]] = [3.0, 4.0, -2.0]
    start = named_positions(sk, forward_pose(sk, pose))["LWRIST"]
    goal = start + np.array([4.0, 6.0, 8.0])
    r = position_joint(sk, pose, "LWRIST", goal)
    assert r.status == "reached"
    got = named_positions(sk, forward_pose(sk, r.pose))["LWRIST"]
    assert np.linalg.norm(got - goal) < 1e-5
    np.testing.assert_array_equal(r.pose.shifts, pose.shifts)
    assert limit_mask(sk, r.pose.angles[None]).all()
    # the torso itself, moved as a body part: the shift comes along
    t = position_joint(sk, pose, "UPPERTORSO", named_positions(sk, forward_pose(sk, pose))["UPPERTORSO"] + 1.0)
    np.testing.assert_array_equal(t.pose.shifts, pose.shifts)
