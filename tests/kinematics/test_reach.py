"""The analytic two-segment reach: exactness, limits, completeness against dense swivel sampling."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.io.figure import build_skeleton
from aohm.kinematics import reach, sphere
from aohm.kinematics.reasons import GoalError
from aohm.kinematics.fk import forward, forward_pose
from aohm.model.pose import Pose, limit_mask
from aohm.model.rotation import direction, swing_twist_angles, wrap_radians

LIMBS = ["RWRIST", "LWRIST", "RANKLE", "LANKLE"]

# A second arm whose shoulder patch is a non-convex star reaching over φ = ±180° (the rest arm
# hangs at θ = 90°, φ = 180°, inside it).
STAR_ARM = """AOHM-FIGURE 1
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
    polygon 100 -157.5   45 -112.5   100 -67.5   45 -22.5   100 22.5   45 67.5   100 112.5   45 157.5
    psi     -60 75
joint ELBOW parent SHOULDER
    at      0 10 0
    motion  flexion twist
    pole    0 -1 0
    zero    0 0 1
    theta   0 150
    psi     -80 80
joint WRIST parent ELBOW
    at      0 -22 0
    motion  spherical
    pole    0 -1 0
    zero    0 0 1
    theta   0 70
    tip     0 -35 0
"""


@pytest.fixture(scope="module")
def star_arm():
    return build_skeleton(STAR_ARM, "star-arm.file")


# The same arm with range limits instead of a patch: θ a band between two small circles, φ a
# wedge from 100° round through 180° to 260°.
RANGE_ARM = STAR_ARM.replace(
    "    polygon 100 -157.5   45 -112.5   100 -67.5   45 -22.5   100 22.5   45 67.5   100 112.5   45 157.5\n",
    "    theta   20 125\n    phi     100 260\n",
)


@pytest.fixture(scope="module")
def range_arm():
    sk = build_skeleton(RANGE_ARM, "range-arm.file")
    assert sk.limits[sk.index["SHOULDER"]].polygon is None
    return sk


def random_limb_poses(sk, limb, n, rng, base=None):
    """n poses with the limb's upper and middle joints drawn uniformly inside their limits."""
    angles = np.broadcast_to(sk.rest_state if base is None else base, (n, len(sk), 3)).copy()
    lim = sk.limits[limb.upper]
    got = []
    while sum(len(g) for g in got) < n:
        s = np.column_stack([rng.uniform(0, 180, 4 * n), rng.uniform(-180, 180, 4 * n), rng.uniform(-180, 180, 4 * n)])
        got.append(s[lim.inside(s)])
    angles[:, limb.upper] = np.concatenate(got)[:n]
    fl = sk.limits[limb.middle].theta
    angles[:, limb.middle, 0] = rng.uniform(fl.lo, fl.hi, n)
    angles[:, limb.middle, 2] = rng.uniform(-30, 30, n)
    return angles


def independent_states(sk, limb, pose, goal, alphas, e1, e2):
    """Upper and middle joint states for each swivel, computed from world geometry alone:
    the elbow on its circle, then the upper joint's rotation as the frame change taking
    (segment, bend plane) from rest to the posed triangle, read by swing_twist_angles."""
    posed = forward_pose(sk, pose)
    u, m = limb.upper, limb.middle
    parent = sk.parents[u]
    frame = (posed.rotations[parent] if parent >= 0 else np.eye(3)) @ sk.limit_frames[u]
    shoulder = posed.positions[u]
    lu, ll = limb.upper_length, limb.lower_length
    v = goal - shoulder
    d = np.linalg.norm(v)
    axis = v / d
    cb = (lu * lu + d * d - ll * ll) / (2 * lu * d)
    sb = np.sqrt(max(0.0, 1 - cb * cb))
    # the elbow positions on the circle (world), the swivel measured with the solver's e1, e2
    elbows = shoulder + lu * (cb * axis + sb * (np.cos(alphas)[:, None] * e1 + np.sin(alphas)[:, None] * e2))
    up = frame.T @ ((elbows - shoulder) / lu).T  # (3, M) in U's limit frame
    fo = frame.T @ ((goal - elbows) / ll).T
    flex = np.degrees(np.arccos(np.clip((d * d - lu * lu - ll * ll) / (2 * lu * ll), -1, 1)))
    # forearm at this flexion in U's twist-free body frame, at zero twist
    k = sk.rest_correction[u] @ sk.limit_frames[m]
    h = k @ direction(np.radians(flex), np.radians(sk.rest_state[m, 1]))

    def frame_of(a, b):
        x = b - (b @ a) * a if b.ndim == 1 else b - np.sum(b * a, 0) * a
        x = x / np.linalg.norm(x, axis=0)
        return np.stack([a, x, np.cross(a, x, axis=0)], axis=1)  # columns a, x, a × x

    rest = frame_of(np.array([0, 0, 1.0]), h)
    posed_f = np.moveaxis(frame_of(up, fo), -1, 0)  # (M, 3, 3)
    rot = posed_f @ rest.T
    t, p, s = swing_twist_angles(rot)
    states = np.degrees(np.stack([t, p, s], axis=-1))
    return states, flex


def sample_feasible(sk, limb, pose, goal, circle, n=3600):
    alphas = np.linspace(-np.pi, np.pi, n, endpoint=False)
    states, flex = independent_states(sk, limb, pose, goal, alphas, circle.e1, circle.e2)
    ok = sk.limits[limb.upper].inside(states)
    return alphas, ok, states, flex


# --- limbs of any figure -----------------------------------------------------------------------
def test_limb_of_finds_every_arm_and_leg(skeleton, arm_skeleton):
    for name in LIMBS:
        limb = reach.limb_of(skeleton, name)
        assert limb is not None
        up, mid, end = limb.names
        assert end == name and skeleton.parent_of(name) == mid and skeleton.parent_of(mid) == up
    arm = reach.limb_of(arm_skeleton, "WRIST")
    assert arm.names == ("SHOULDER", "ELBOW", "WRIST")
    assert arm.upper_length == pytest.approx(30) and arm.lower_length == pytest.approx(30)
    for name in ["NECK", "RELBOW", "WAIST", "UPPERTORSO", "LSHOULDER", "THROAT"]:
        assert reach.limb_of(skeleton, name) is None


# --- exactness and limits --------------------------------------------------------------------
@pytest.mark.parametrize("name", LIMBS)
@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_goals_from_in_limit_poses_are_reached_exactly_within_limits(skeleton, name, seed):
    rng = np.random.default_rng(seed)
    limb = reach.limb_of(skeleton, name)
    n = 40
    target = random_limb_poses(skeleton, limb, n, rng)
    roots = np.broadcast_to(skeleton.rest_root(), (n, 3))
    goals = forward(skeleton, roots, target).positions[:, limb.end]
    start = random_limb_poses(skeleton, limb, n, rng)  # solve from other in-limit poses
    out, ok, reasons = reach.reach_batch(skeleton, roots, start, name, goals)
    assert ok.all(), [r for r in reasons if r]
    got = forward(skeleton, roots, out).positions[:, limb.end]
    assert np.max(np.linalg.norm(got - goals, axis=1)) < 1e-6
    assert limit_mask(skeleton, out).all()
    # only the limb's upper and middle joints move, and the end joint keeps its state
    moved = np.any(out != start, axis=(0, 2))
    assert set(np.flatnonzero(moved)) <= {limb.upper, limb.middle}
    assert np.array_equal(out[:, limb.middle, 1:], start[:, limb.middle, 1:])


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_other_figures_and_a_star_shaped_patch_over_the_wrap(arm_skeleton, star_arm, range_arm, seed):
    rng = np.random.default_rng(seed)
    for sk in (arm_skeleton, star_arm, range_arm):
        limb = reach.limb_of(sk, "WRIST")
        n = 30
        target = random_limb_poses(sk, limb, n, rng)
        roots = np.zeros((n, 3))
        goals = forward(sk, roots, target).positions[:, limb.end]
        out, ok, reasons = reach.reach_batch(sk, roots, sk.rest_state, "WRIST", goals)
        assert ok.all(), [r for r in reasons if r]
        got = forward(sk, roots, out).positions[:, limb.end]
        assert np.max(np.linalg.norm(got - goals, axis=1)) < 1e-6
        assert limit_mask(sk, out).all()


def test_the_star_patch_really_is_non_convex_and_crosses_the_wrap(star_arm):
    poly = star_arm.limits[star_arm.index["SHOULDER"]].polygon
    phis = np.array([v[1] for v in poly.vertices])
    assert phis.min() < -150 and phis.max() > 150
    # a point between two arms of the star on the great circle joining two outer tips is outside
    a, b = poly.units[0], poly.units[2]
    mid = (a + b) / np.linalg.norm(a + b)
    assert not poly.contains_directions(mid[None])[0]


# --- completeness and interval ends ------------------------------------------------------------
def random_goals(sk, limb, pose, rng, n):
    posed = forward_pose(sk, pose)
    near, far = reach.reach_distance_range(limb)
    d = rng.uniform(near + 0.5, far - 0.01, n)
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return posed.positions[limb.upper] + d[:, None] * v


@pytest.mark.parametrize(
    "figure,name",
    [("default", "RWRIST"), ("default", "LANKLE"), ("star", "WRIST"), ("arm", "WRIST"), ("ranges", "WRIST")],
)
@settings(max_examples=5, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_solver_is_complete_against_3600_swivel_samples(
    skeleton, arm_skeleton, star_arm, range_arm, figure, name, seed
):
    sk = {"default": skeleton, "star": star_arm, "arm": arm_skeleton, "ranges": range_arm}[figure]
    rng = np.random.default_rng(seed)
    limb = reach.limb_of(sk, name)
    pose = Pose.initial(sk)
    for goal in random_goals(sk, limb, pose, rng, 6):
        circle = reach.swivel_circle(sk, pose, name, goal)
        alphas, ok, states, flex = sample_feasible(sk, limb, pose, goal, circle)
        lo, hi = sk.limits[limb.middle].theta.lo, sk.limits[limb.middle].theta.hi
        sol = reach.solve(sk, limb, pose.root, pose.angles, goal[None])
        if not lo <= flex <= hi:
            assert sol.code[0] == reach.FLEXION and not sol.ok[0]
            continue
        if ok.any():
            assert sol.ok[0], reach.reason_text(sol)
        if not sol.ok[0]:
            assert sol.code[0] in (reach.NO_PATCH, reach.NO_TWIST, reach.NO_BOTH)
            assert not ok.any()
        # the samples the intervals hold are exactly the feasible ones (away from the ends)
        inside = sphere.interval_contains(circle.feasible, alphas)
        ends = [x for iv in circle.feasible for x in iv]
        far = np.ones(len(alphas), bool)
        for x in ends:
            far &= sphere.circular_distance(alphas, x) > 1e-6
        assert np.array_equal(inside[far], ok[far])


def check_interval_ends(sk, name, rng, goals=8) -> int:
    limb = reach.limb_of(sk, name)
    pose = Pose.initial(sk)
    checked = 0
    for goal in random_goals(sk, limb, pose, rng, goals):
        circle = reach.swivel_circle(sk, pose, name, goal)
        for s, e in circle.feasible:
            if e - s >= 2 * np.pi - 1e-12 or e - s < 1e-5:
                continue
            probe = np.array([s - 1e-6, s + 1e-6, e - 1e-6, e + 1e-6])
            states, _ = independent_states(sk, limb, pose, goal, probe, circle.e1, circle.e2)
            inside = sk.limits[limb.upper].inside(states, tol=0.0)
            assert list(inside) == [False, True, True, False], (s, e, inside)
            checked += 1
    return checked


@pytest.mark.parametrize(
    "figure,name", [("default", "RWRIST"), ("default", "RANKLE"), ("star", "WRIST"), ("ranges", "WRIST")]
)
@settings(max_examples=5, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_interval_ends_agree_with_sampling_to_a_micro_radian(skeleton, star_arm, range_arm, figure, name, seed):
    sk = {"default": skeleton, "star": star_arm, "ranges": range_arm}[figure]
    check_interval_ends(sk, name, np.random.default_rng(seed))


def test_interval_ends_are_really_probed(skeleton, star_arm):
    assert check_interval_ends(skeleton, "RWRIST", np.random.default_rng(1), 20) >= 5
    assert check_interval_ends(star_arm, "WRIST", np.random.default_rng(1), 20) >= 5


# --- policies and messages ---------------------------------------------------------------------
def test_closest_is_continuous_along_a_path(skeleton):
    limb = reach.limb_of(skeleton, "RWRIST")
    pose = Pose.initial(skeleton)
    p0 = forward_pose(skeleton, pose).positions[limb.upper]
    # a 20 cm sweep across the front of the body in 0.05 cm steps, each from the last result
    ts = np.linspace(0, 1, 401)
    path = p0 + np.array([-10, -25, 25.0]) + ts[:, None] * np.array([20.0, 10.0, 0.0])
    prev = reach.reach_batch(skeleton, pose.root, pose.angles, "RWRIST", path[:1])[0][0]
    worst_angle = worst_elbow = 0.0
    for g in path[1:]:
        out, ok, _ = reach.reach_batch(skeleton, pose.root, prev, "RWRIST", g[None])
        assert ok[0]
        step = wrap_radians(np.radians(out[0] - prev))[[limb.upper, limb.middle]]
        worst_angle = max(worst_angle, np.max(np.abs(step)))
        e0 = forward(skeleton, pose.root, prev).positions[limb.middle]
        e1 = forward(skeleton, pose.root, out[0]).positions[limb.middle]
        worst_elbow = max(worst_elbow, np.linalg.norm(e1 - e0))
        prev = out[0]
    # 0.056 cm goal steps: the elbow moves by a similar amount, the angles by a fraction of a degree
    assert worst_elbow < 0.5
    assert np.degrees(worst_angle) < 1.0


def test_swivel_policies(skeleton):
    pose = Pose.initial(skeleton)
    limb = reach.limb_of(skeleton, "RWRIST")
    goal = forward_pose(skeleton, pose).positions[limb.upper] + [-5, -20, 30]
    circle = reach.swivel_circle(skeleton, pose, "RWRIST", goal)
    assert circle.feasible
    big = sphere.largest_interval(circle.feasible)
    sol = reach.solve(skeleton, limb, pose.root, pose.angles, goal[None], "largest")
    assert sol.alpha[0] == pytest.approx(sphere.interval_middle(big))
    inside = sphere.interval_middle(big) + 0.2 * (big[1] - big[0])
    sol = reach.solve(skeleton, limb, pose.root, pose.angles, goal[None], np.degrees(inside))
    assert sphere.circular_distance(sol.alpha[0], inside) < 1e-12
    # a pole target: the elbow ends on the circle point nearest the target's side
    target = circle.points(inside) + 50 * (circle.points(inside) - circle.centre)
    sol = reach.solve(skeleton, limb, pose.root, pose.angles, goal[None], target)
    assert sphere.circular_distance(sol.alpha[0], inside) < 1e-9
    elbow = forward(skeleton, pose.root, sol.angles[0]).positions[limb.middle]
    assert np.allclose(elbow, circle.points(sol.alpha[0]), atol=1e-9)
    # an explicit swivel outside the allowed set stops at the nearest allowed end
    blocked = sphere.interval_middle(sphere.largest_interval(circle.blocked))
    sol = reach.solve(skeleton, limb, pose.root, pose.angles, goal[None], np.degrees(blocked))
    assert sol.ok[0] and sphere.interval_contains(circle.feasible, sol.alpha[:1])[0]


def test_reasons_name_the_problem(skeleton):
    pose = Pose.initial(skeleton)
    limb = reach.limb_of(skeleton, "RWRIST")
    sh = forward_pose(skeleton, pose).positions[limb.upper]
    out, ok, reasons = reach.reach_batch(
        skeleton, pose.root, pose.angles, "RWRIST", np.array([sh + [0, 0, 80.0], sh + [0, -1, 10.0], sh + [0, -0.5, 0]])
    )
    assert not ok.any()
    assert reasons[0].startswith("too far by 23 cm")
    assert "RELBOW flexion limit" in reasons[1]
    assert reasons[2].startswith("too close")
    assert np.array_equal(out, np.broadcast_to(pose.angles, out.shape))  # inputs kept
    # straight behind the back at full bend: no swivel holds the shoulder's patch
    behind = sh + 40 * np.array([0.3, 0.0, -1.0]) / np.linalg.norm([0.3, 0.0, -1.0])
    sol = reach.solve(skeleton, limb, pose.root, pose.angles, behind[None])
    assert not sol.ok[0] and "no swivel inside the limits" in reach.reason_text(sol)


def test_swivel_circle_geometry(skeleton):
    pose = Pose.initial(skeleton)
    limb = reach.limb_of(skeleton, "LWRIST")
    posed = forward_pose(skeleton, pose)
    goal = posed.positions[limb.upper] + [8, -25, 25]
    c = reach.swivel_circle(skeleton, pose, "LWRIST", goal)
    pts = c.points(np.linspace(-np.pi, np.pi, 50))
    assert np.allclose(np.linalg.norm(pts - posed.positions[limb.upper], axis=1), limb.upper_length)
    assert np.allclose(np.linalg.norm(pts - goal, axis=1), limb.lower_length)
    # feasible and blocked share the circle; feasible is twist ∩ patch (on a grid, off the ends)
    grid = np.linspace(-np.pi, np.pi, 3601)[:-1] + 1e-5
    ends = [x for ivs in (c.feasible, c.twist_ok, c.patch_ok) for iv in ivs for x in iv]
    off = np.all([sphere.circular_distance(grid, x) > 1e-6 for x in ends] or [True], axis=0)
    feasible = sphere.interval_contains(c.feasible, grid)
    assert np.array_equal(feasible[off], ~sphere.interval_contains(c.blocked, grid)[off])
    both = sphere.interval_contains(c.twist_ok, grid) & sphere.interval_contains(c.patch_ok, grid)
    assert np.array_equal(feasible[off], both[off])


@pytest.mark.parametrize(
    "figure,name", [("default", "RWRIST"), ("default", "LANKLE"), ("star", "WRIST"), ("ranges", "WRIST")]
)
@pytest.mark.parametrize("swivel", ["closest", "largest", 30.0])
def test_single_goal_path_agrees_with_the_vectorised_one(skeleton, star_arm, range_arm, figure, name, swivel):
    sk = {"default": skeleton, "star": star_arm, "ranges": range_arm}[figure]
    rng = np.random.default_rng(11)
    limb = reach.limb_of(sk, name)
    n = 60
    target = random_limb_poses(sk, limb, n, rng)
    roots = np.broadcast_to(sk.rest_root(), (n, 3))
    posed = forward(sk, roots, target)
    goals = np.concatenate(
        [posed.positions[:, limb.end], posed.positions[:, limb.upper] + rng.normal(size=(n, 3)) * 30]
    )
    roots = np.broadcast_to(sk.rest_root(), (2 * n, 3))
    start = random_limb_poses(sk, limb, 2 * n, rng)
    batch = reach.solve(sk, limb, roots, start, goals, swivel)
    for i in range(2 * n):
        one = reach.solve(sk, limb, roots[i], start[i], goals[i][None], swivel)
        assert one.code[0] == batch.code[i]
        assert np.allclose(one.angles[0], batch.angles[i], atol=1e-7)
        for which in ("feasible", "patch", "twist"):
            a, b = reach.intervals(one, 0, which), reach.intervals(batch, i, which)
            assert len(a) == len(b) and np.allclose(np.reshape(a, (-1, 2)), np.reshape(b, (-1, 2)), atol=1e-9)
        if one.ok[0]:
            assert np.allclose(one.achieved, goals[i], atol=1e-6)


@pytest.mark.parametrize("shoulder", [(0, 0, 0), (0, 0, 30), (1e-9, 50, 10), (30, 180, -80), (90, 180, 0)])
@pytest.mark.parametrize("elbow", [0.0, 1e-10, 1e-6, 60.0, 145.0])
def test_straight_folded_and_on_pole_arms_are_reached(skeleton, shoulder, elbow):
    pose = Pose.initial(skeleton)
    target = pose.copy()
    target.angles[skeleton.index["RSHOULDER"]] = shoulder
    target.angles[skeleton.index["RELBOW"], 0] = elbow
    limb = reach.limb_of(skeleton, "RWRIST")
    goal = forward_pose(skeleton, target).positions[limb.end]
    for swivel in ("closest", "largest"):
        for angles in (pose.angles[None], np.repeat(pose.angles[None], 2, axis=0)):  # single and batched
            n = len(angles)
            out, ok, reasons = reach.reach_batch(
                skeleton, np.repeat(pose.root[None], n, 0), angles, "RWRIST", np.repeat(goal[None], n, 0), swivel
            )
            assert ok.all(), reasons
            got = forward(skeleton, np.repeat(pose.root[None], n, 0), out).positions[:, limb.end]
            assert np.max(np.linalg.norm(got - goal, axis=1)) < 1e-6
            assert limit_mask(skeleton, out).all()


def test_single_goal_path_follows_the_body_above_the_limb(skeleton):
    """The single-goal path remembers the frame the limb hangs from between calls (a drag keeps
    the body still); a pose whose root or chain above the limb moved is solved in its own frame."""
    rng = np.random.default_rng(23)
    limb = reach.limb_of(skeleton, "RWRIST")
    above = int(limb.ancestors[-1])
    bodies = []
    for k in range(4):
        p = Pose.initial(skeleton)
        if k % 2:
            p.angles[above] += [10.0 * k, 5.0, -7.0 * k]
        if k == 3:
            p.root = p.root + [3.0, -2.0, 1.5]
        bodies.append(p)
    for p in bodies + bodies[::-1] + [bodies[0], bodies[0]]:
        target = p.copy()
        target.angles = random_limb_poses(skeleton, limb, 1, rng, base=p.angles)[0]
        goal = forward_pose(skeleton, target).positions[limb.end]
        one = reach.solve(skeleton, limb, p.root, p.angles, goal[None])
        assert one.ok[0]
        got = forward(skeleton, p.root, one.angles[0]).positions[limb.end]
        assert np.linalg.norm(got - goal) < 1e-6
        assert np.linalg.norm(np.asarray(one.achieved) - got) < 1e-9
        both = reach.solve(skeleton, limb, np.stack([p.root] * 2), np.stack([p.angles] * 2), np.stack([goal] * 2))
        assert np.allclose(one.angles[0], both.angles[0], atol=1e-7)


def test_swivel_shapes_per_frame_angles_and_pole_targets(skeleton):
    """Three frames' own swivel angles are (3, 1) — a (3,) is always a pole target — and any
    other shape is refused, in the batched and the single-goal path alike."""
    pose = Pose.initial(skeleton)
    limb = reach.limb_of(skeleton, "RWRIST")
    sh = forward_pose(skeleton, pose).positions[limb.upper]
    goals = sh + np.array([[-5, -20, 30.0], [-4, -21, 29.0], [-6, -19, 31.0]])
    roots = np.broadcast_to(pose.root, (3, 3))
    angles = np.broadcast_to(pose.angles, (3, len(skeleton), 3))
    per_frame = np.array([[10.0], [20.0], [30.0]])
    both = reach.solve(skeleton, limb, roots, angles, goals, per_frame)
    for i in range(3):
        one = reach.solve(skeleton, limb, roots[i], angles[i], goals[i][None], float(per_frame[i, 0]))
        assert np.allclose(both.angles[i], one.angles[0], atol=1e-9)
    pole = sh + [50.0, 0.0, 0.0]
    as_point = reach.solve(skeleton, limb, roots, angles, goals, pole)
    per_row = reach.solve(skeleton, limb, roots, angles, goals, np.repeat(pole[None], 3, 0))
    assert np.array_equal(as_point.angles, per_row.angles)
    four = np.concatenate([goals, goals[:1]])
    sol = reach.solve(
        skeleton,
        limb,
        np.broadcast_to(pose.root, (4, 3)),
        np.broadcast_to(pose.angles, (4, len(skeleton), 3)),
        four,
        np.array([10.0, 20.0, 30.0, 40.0]),
    )
    assert sol.ok.all()
    for bad in ([1.0, 2.0], np.zeros((3, 2)), np.zeros((2, 3, 3))):
        with pytest.raises(GoalError):
            reach.solve(skeleton, limb, roots, angles, goals, bad)
    for bad in ([1.0, 2.0], [1.0, 2.0, 3.0, 4.0], np.zeros((2, 3))):
        with pytest.raises(GoalError):
            reach.solve(skeleton, limb, pose.root, pose.angles, goals[0][None], bad)
