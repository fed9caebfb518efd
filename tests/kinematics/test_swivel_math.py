"""The reach's formulas, written once: on floats (one goal) and on arrays (many) they give the
same numbers, and they agree with independent computations (the law of cosines, the equation
they solve)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics import reach, swivel_math as sm
from aohm.kinematics.solution import LimbSolve
from aohm.kinematics.swivel import elbow_circle
from aohm.model.pose import Pose

lengths = st.floats(5.0, 60.0)
unit = st.floats(0.0, 1.0)


@settings(max_examples=80, deadline=None)
@given(st.floats(-5, 5), st.floats(-5, 5), st.floats(-5, 5))
def test_roots_solve_their_equation_on_floats_and_arrays(c0, c1, c2):
    roots = sm.cos_sin_roots(c0, c1, c2, sm.FLOATS)
    arrays = sm.cos_sin_roots(np.array([c0]), np.array([c1]), np.array([c2]), sm.ARRAYS)
    for a, b in zip(roots, arrays):
        assert (math.isnan(a) and np.isnan(b[0])) or a == b[0]
        if not math.isnan(a):
            assert -math.pi <= a <= math.pi  # wrapped (rounding may give π itself)
            assert abs(c0 + c1 * math.cos(a) + c2 * math.sin(a)) < 1e-9 * max(1.0, math.hypot(c1, c2))
    r = math.hypot(c1, c2)
    if r > 1e-9 and abs(c0) < r * (1 - 1e-9):  # the line meets the circle: two roots
        assert not any(math.isnan(a) for a in roots)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from(["RWRIST", "LWRIST", "LANKLE", "RANKLE"]))
def test_one_goal_on_floats_is_one_row_of_the_arrays(skeleton, seed, joint):
    limb = reach.limb_of(skeleton, joint)
    rng = np.random.default_rng(seed)
    w = rng.normal(size=(20, 3)) * rng.uniform(1, limb.reach * 1.1, (20, 1))
    cur = rng.uniform(-10, 100, 20)
    many = elbow_circle(limb, (w[:, 0], w[:, 1], w[:, 2]), cur, sm.ARRAYS)
    for i in range(20):
        one = elbow_circle(limb, tuple(map(float, w[i])), float(cur[i]), sm.FLOATS)
        for f in dataclasses.fields(one):
            a, b = getattr(one, f.name), getattr(many, f.name)
            assert np.allclose(_flat(a), _flat(b, i), atol=1e-12, equal_nan=True), f.name


def _flat(x, i=None):
    """Every number of a component structure (goal i's row of an arrays one)."""
    if isinstance(x, tuple):
        return np.concatenate([_flat(p, i) for p in x])
    return np.array([float(x if i is None else np.reshape(x, -1)[i])])


def test_a_solve_is_a_plain_dataclass_of_its_declared_fields(skeleton):
    pose = Pose.initial(skeleton)
    limb = reach.limb_of(skeleton, "RWRIST")
    sh = reach.parent_frames(skeleton, limb, pose.root, pose.angles)[1][0]
    names = {f.name for f in dataclasses.fields(LimbSolve)}
    for goals in ([sh + [-5, -20, 30.0]], [sh + [-5, -20, 30.0], sh + [0, 0, 90.0]]):
        n = len(goals)
        sol = reach.solve(skeleton, limb, np.tile(pose.root, (n, 1)), np.tile(pose.angles, (n, 1, 1)), goals)
        assert dataclasses.is_dataclass(sol) and set(vars(sol)) == names
        reach.intervals(sol, 0)  # the intervals are asked for: still nothing added
        reach.reason_text(sol, n - 1)
        assert set(vars(sol)) == names


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from(["RWRIST", "LANKLE"]))
def test_the_limb_s_own_forward_kinematics_is_the_figure_s(skeleton, seed, joint):
    from aohm.kinematics.fk import forward

    sk = skeleton
    limb = reach.limb_of(sk, joint)
    rng = np.random.default_rng(seed)
    angles = sk.rest_state + rng.uniform(-60, 60, (8, len(sk), 3)) * sk.free
    roots = sk.rest_root() + rng.uniform(-10, 10, (8, 3))
    frames, origin = reach.parent_frames(sk, limb, roots, angles)
    r = np.radians(angles)
    k = sk.rest_correction[limb.upper] @ sk.limit_frames[limb.middle]
    u, m = r[:, limb.upper], r[:, limb.middle]
    many = sm.limb_end(
        tuple(map(tuple, k)),
        (u[:, 0], u[:, 1], u[:, 2]),
        m[:, 0],
        m[:, 1],
        limb.upper_length,
        limb.lower_length,
        sm.ARRAYS,
    )
    ends = origin + np.einsum("nab,nb->na", frames, np.stack(many, axis=-1))
    np.testing.assert_allclose(ends, forward(sk, roots, angles).positions[:, limb.end], atol=1e-9)
    kt = tuple(tuple(map(float, row)) for row in k)
    for i in range(8):
        one = sm.limb_end(
            kt, tuple(map(float, u[i])), float(m[i, 0]), float(m[i, 1]), limb.upper_length, limb.lower_length, sm.FLOATS
        )
        np.testing.assert_allclose(one, [x[i] for x in many], atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_components_are_numpy_s_products_and_s(seed):
    from aohm.kinematics import components as cp
    from aohm.model.rotation import swing_twist

    rng = np.random.default_rng(seed)
    a, b, v = rng.normal(size=(3, 3)), rng.normal(size=(3, 3)), rng.normal(size=3)
    rows = lambda m: tuple(tuple(map(float, r)) for r in m)  # noqa: E731
    np.testing.assert_allclose(cp.mat_mul(rows(a), rows(b)), a @ b, atol=1e-12)
    np.testing.assert_allclose(cp.mat_vec(rows(a), tuple(v)), a @ v, atol=1e-12)
    np.testing.assert_allclose(cp.mat_tvec(rows(a), tuple(v)), a.T @ v, atol=1e-12)
    t, p, q = rng.uniform(-3, 3, (3, 5))
    many = cp.swing_rows(t, p, q, cp.ARRAYS)
    np.testing.assert_allclose(np.moveaxis(np.array(many), -1, 0), swing_twist(t, p, q), atol=1e-12)
    np.testing.assert_allclose(
        cp.swing_rows(float(t[0]), float(p[0]), float(q[0]), cp.FLOATS), swing_twist(t[0], p[0], q[0]), atol=1e-12
    )
