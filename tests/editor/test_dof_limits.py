"""One degree of freedom's allowed values with the other two held: checked
against a dense, independent scan with the limits' own inside test."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.editor.dof_limits import allowed_intervals, domain, stop_at_limit
from aohm.model.pose import check_state, joint_limit_mask

SPHERICAL = ["RWRIST", "LSHOULDER", "RSHOULDER", "UPPERTORSO", "RHIP", "LANKLE", "NECK", "RELBOW", "RKNEE"]


def scan(sk, j, state, k, n=20001):
    lo, hi = domain(sk, j, k)
    xs = np.linspace(lo, hi, n)
    states = np.repeat(np.asarray(state, float)[None], n, axis=0)
    states[:, k] = xs
    return xs, joint_limit_mask(sk, j, states)


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(SPHERICAL), st.integers(0, 2), st.floats(0, 180), st.floats(-180, 180), st.floats(-90, 90))
def test_the_intervals_are_what_a_dense_scan_finds(skeleton, name, k, theta, phi, psi):
    j = skeleton.joint_index(name)
    if not skeleton.free[j, k]:
        return
    state = np.where(skeleton.free[j], [theta, phi, psi], skeleton.rest_state[j])
    ivs = allowed_intervals(skeleton, j, state, k)
    xs, ok = scan(skeleton, j, state, k)
    inside_any = np.zeros(len(xs), bool)
    for a, b in ivs:
        assert a <= b
        for v in (a, b, (a + b) / 2):
            s = state.copy()
            s[k] = v
            check_state(skeleton, j, s)  # every value given is one the joint takes
        lo, hi = domain(skeleton, j, k)
        for shift in (-360.0, 0.0, 360.0):
            inside_any |= (xs + shift >= a - 1e-6) & (xs + shift <= b + 1e-6)
    # the scan's allowed samples lie in the intervals (away from edges the two agree exactly)
    interior = ok.copy()
    interior[1:] &= ok[:-1]
    interior[:-1] &= ok[1:]
    assert inside_any[interior].all()
    outside = ~ok
    outside[1:] &= ~ok[:-1]
    outside[:-1] &= ~ok[1:]
    assert not (inside_any & outside).any()


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(SPHERICAL), st.integers(0, 2), st.floats(-400, 400))
def test_a_value_outside_stops_at_the_nearest_allowed_one(skeleton, name, k, value):
    j = skeleton.joint_index(name)
    if not skeleton.free[j, k]:
        return
    state = skeleton.rest_state[j].copy()
    stop = stop_at_limit(skeleton, j, state, k, value)
    trial = state.copy()
    trial[k] = value
    if joint_limit_mask(skeleton, j, trial[None])[0]:
        assert stop is None
        return
    assert stop is not None
    s = state.copy()
    s[k] = stop.value
    check_state(skeleton, j, s)
    xs, ok = scan(skeleton, j, state, k)
    lo, hi = domain(skeleton, j, k)
    period = 360.0 if k else None

    def dist(a, b):
        d = abs(a - b)
        return min(d % 360.0, 360.0 - d % 360.0) if period else d

    best = min(dist(x, value) for x in xs[ok])
    assert dist(stop.value, value) <= best + 1e-6
    assert "stops at" in stop.message and skeleton.names[j] in stop.message


def test_the_issue_message_for_a_wrist_at_phi_zero(skeleton):
    j = skeleton.joint_index("RWRIST")
    state = np.array([0.0, 0.0, 0.0])
    stop = stop_at_limit(skeleton, j, state, 0, 100.0)
    assert stop.value == pytest.approx(20.0, abs=1e-6)
    assert stop.message.startswith("RWRIST θ stops at 20° here: allowed 0–20° at φ = 0°")
