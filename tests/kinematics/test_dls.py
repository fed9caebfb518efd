"""Damped least squares with limits: goals made by forward kinematics, kept points, weights."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.errors import AohmError
from aohm.kinematics.dls import movers_for, point_index, solve_dls
from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model.pose import Pose, limit_mask


def where(sk, pose, name):
    return named_positions(sk, forward_pose(sk, pose))[name]


def random_chain_pose(sk, names, rng):
    """The initial pose with the named joints drawn inside their limits (rejection sampling)."""
    pose = Pose.initial(sk)
    for n in names:
        j = sk.index[n]
        lim = sk.limits[j]
        for _ in range(1000):
            s = sk.rest_state[j] + np.where(sk.free[j], rng.uniform(-40, 40, 3), 0.0)
            if lim.inside(s):
                pose.angles[j] = s
                break
    return pose


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_goals_from_in_limit_poses_are_reached_within_limits(skeleton, seed):
    rng = np.random.default_rng(seed)
    chain = ["UPPERTORSO", "THROAT", "LCLAVICLE", "LSHOULDER", "LELBOW", "LWRIST"]
    target = random_chain_pose(skeleton, chain, rng)
    assert limit_mask(skeleton, target.angles[None]).all()
    goal = where(skeleton, target, "LWRIST.end")
    start = Pose.initial(skeleton)
    r = solve_dls(skeleton, start, {"LWRIST.end": goal})
    assert limit_mask(skeleton, r.pose.angles[None]).all()
    assert np.linalg.norm(where(skeleton, r.pose, "LWRIST.end") - goal) == pytest.approx(r.distances["LWRIST.end"])
    assert r.converged and r.distances["LWRIST.end"] < 1e-6
    assert start == Pose.initial(skeleton)  # the input pose is not touched
    # only the chain above the hand moved; the body stayed put
    assert np.array_equal(r.pose.root, start.root)
    moved = {skeleton.names[j] for j in np.flatnonzero(np.any(r.pose.angles != start.angles, axis=1))}
    assert moved <= set(chain)


@pytest.mark.parametrize("seed", [36680])
def test_a_goal_the_descent_stops_short_of_is_reached_by_a_restart(skeleton, seed):
    """From rest, plain Levenberg–Marquardt stops 0.94 cm short of this in-limit goal (a local
    minimum the limits make); the restarts from the stuck pose reach it, within the limits."""
    from aohm.kinematics import dls

    rng = np.random.default_rng(seed)
    chain = ["UPPERTORSO", "THROAT", "LCLAVICLE", "LSHOULDER", "LELBOW", "LWRIST"]
    goal = where(skeleton, random_chain_pose(skeleton, chain, rng), "LWRIST.end")
    start = Pose.initial(skeleton)
    old = dls.RESTARTS
    try:
        dls.RESTARTS = 0
        plain = solve_dls(skeleton, start, {"LWRIST.end": goal})
    finally:
        dls.RESTARTS = old
    assert not plain.converged and plain.distances["LWRIST.end"] > 0.1
    r = solve_dls(skeleton, start, {"LWRIST.end": goal})
    assert r.converged and np.linalg.norm(where(skeleton, r.pose, "LWRIST.end") - goal) < 1e-6
    assert limit_mask(skeleton, r.pose.angles[None]).all()


def test_a_goal_beyond_the_chain_is_not_restarted(skeleton):
    """A goal farther than the arm reaches stops short whatever the start: no restarts."""
    pose = Pose.initial(skeleton)
    goal = where(skeleton, pose, "LWRIST.end") + [200.0, 0.0, 0.0]
    r = solve_dls(skeleton, pose, {"LWRIST.end": goal}, iterations=50)
    assert not r.converged and r.iterations <= 50


def test_kept_points_stay_and_the_body_may_shift(skeleton):
    pose = Pose.initial(skeleton)
    feet = {n: where(skeleton, pose, n) for n in ("LANKLE.end", "RANKLE.end")}
    goal = where(skeleton, pose, "NECK.end") + [0.0, -15.0, 10.0]  # bow: the head goes down and forward
    r = solve_dls(skeleton, pose, {"NECK.end": goal}, keep=tuple(feet))
    assert r.converged, r.distances
    for n, p in feet.items():
        assert np.linalg.norm(where(skeleton, r.pose, n) - p) < 1e-6
    assert limit_mask(skeleton, r.pose.angles[None]).all()


def test_movers_are_the_chains_above_the_points(skeleton):
    names = skeleton.names
    got = {names[j] for j in movers_for(skeleton, ["RWRIST"], include_root=False)}
    assert got == {"UPPERTORSO", "THROAT", "RCLAVICLE", "RSHOULDER", "RELBOW"}
    got = {names[j] for j in movers_for(skeleton, ["RWRIST.end"], include_root=True)}
    assert got == {"WAIST", "UPPERTORSO", "THROAT", "RCLAVICLE", "RSHOULDER", "RELBOW", "RWRIST"}
    assert point_index(skeleton, "NECK.end")[0] == "effector"


def test_no_chain_to_solve_is_an_error(skeleton):
    pose = Pose.initial(skeleton)
    with pytest.raises(AohmError, match="no chain to solve"):
        solve_dls(skeleton, pose, {"WAIST": [0, 0, 0]})
    with pytest.raises(AohmError, match="weights"):
        solve_dls(skeleton, pose, {"RWRIST": [0, 100, 0]}, weights={"RWRIST": -1.0})


def test_an_impossible_goal_ends_in_limits_and_closer(skeleton):
    pose = Pose.initial(skeleton)
    goal = where(skeleton, pose, "RWRIST") + [0.0, 200.0, 0.0]
    r = solve_dls(skeleton, pose, {"RWRIST": goal}, iterations=15)
    assert not r.converged
    assert limit_mask(skeleton, r.pose.angles[None]).all()
    assert r.distances["RWRIST"] < np.linalg.norm(where(skeleton, pose, "RWRIST") - goal)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), spread=st.floats(1.0, 60.0))
def test_the_strict_limit_check_implies_the_tolerant_one(skeleton, seed, spread):
    from aohm.model.pose import joint_limit_mask

    rng = np.random.default_rng(seed)
    a = skeleton.rest_state + rng.normal(size=(len(skeleton), 3)) * spread
    a[~skeleton.free] = skeleton.rest_state[~skeleton.free]
    strict = np.array([joint_limit_mask(skeleton, j, a[j], strict=True)[0] for j in range(len(skeleton))])
    tolerant = limit_mask(skeleton, a)
    assert np.all(tolerant[strict])
    assert np.array_equal(tolerant, [bool(skeleton.limits[j].inside(a[j])) for j in range(len(skeleton))])


def test_limit_check_on_a_vertex_meridian_is_the_models(skeleton):
    """φ = 0 runs through a vertex of the wrist patch (θ = 20°): beyond the vertex is outside.
    (The crossing test once counted no crossing there and let such states through.)"""
    j = skeleton.index["RWRIST"]
    for theta in (10.0, 19.0, 27.6, 60.0):
        a = skeleton.rest_state.copy()
        a[j] = (theta, 0.0, 0.0)
        assert bool(limit_mask(skeleton, a[None]).all()) == (theta < 20.0)
