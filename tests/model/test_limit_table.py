"""The limits of every joint tested at once give what each joint's own test gives."""

import numpy as np
from hypothesis import given, settings, strategies as st

from aohm.model.limit_table import limit_table
from aohm.model.pose import joint_limit_mask


def _states(skeleton, seed, n=400):
    """Random states, a third of them on or next to a limit's edge (range ends, polygon
    vertices), where the two tests could part."""
    rng = np.random.default_rng(seed)
    j = len(skeleton)
    s = rng.uniform(-400, 400, (n, j, 3))
    s[: n // 3] = rng.uniform(-180, 180, (n // 3, j, 3))
    for i, lim in enumerate(skeleton.limits):
        edge = s[n // 3 : 2 * n // 3, i]
        for k, r in enumerate(lim.ranges):
            if r is not None:
                edge[:, k] = rng.choice([r.lo, r.hi], len(edge)) + rng.choice([0, 1e-10, -1e-10, 1e-6], len(edge))
        if lim.polygon is not None:
            v = np.asarray(lim.polygon.vertices, float)
            pick = v[rng.integers(0, len(v), len(edge))]
            edge[:, :2] = pick + rng.choice([0, 1e-8, -1e-8, 0.5], (len(edge), 1))
    s[2 * n // 3 : 2 * n // 3 + 20] = skeleton.rest_state  # at rest, the fixed freedoms exact
    return s


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 100_000), st.booleans())
def test_all_joints_at_once_equal_each_joint_alone(skeleton, seed, strict):
    s = _states(skeleton, seed)
    got = limit_table(skeleton).inside(s, strict=strict)
    want = np.stack([joint_limit_mask(skeleton, j, s[:, j], strict=strict) for j in range(len(skeleton))], axis=1)
    assert np.array_equal(got, want)
    assert want.any() and not want.all()  # the draw has both sides of the limits


def test_many_states_go_to_each_joint_alone_with_the_same_answer(skeleton):
    from aohm.model import limit_table as lt

    s = _states(skeleton, 7, n=3 * lt.PER_JOINT_ROWS)
    table = limit_table(skeleton)
    want = np.stack([joint_limit_mask(skeleton, j, s[:, j]) for j in range(len(skeleton))], axis=1)
    assert np.array_equal(table.inside(s), want)
    rows, joints = np.nonzero(np.ones(want.shape, bool))
    assert np.array_equal(table.inside_pairs(s[rows, joints], joints), want[rows, joints])


def test_a_subset_of_joints_in_any_order(skeleton, arm_skeleton):
    for sk in (skeleton, arm_skeleton):
        s = _states(sk, 1)
        joints = np.array([len(sk) - 1, 0, len(sk) // 2])
        got = limit_table(sk).inside(s[:, joints], joints)
        want = np.stack([joint_limit_mask(sk, j, s[:, j]) for j in joints], axis=1)
        assert np.array_equal(got, want)
