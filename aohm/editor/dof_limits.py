"""The values one degree of freedom of a joint may take with the other two held (a typed or dragged value outside the limits stops at the boundary reachable along that degree
of freedom, and the message says what is allowed there).

A θ range is an interval; a polygon limit (thesis Fig. 2.7c) makes the allowed θ depend on φ
and the allowed φ on θ: a meridian or a small circle through the spherical polygon meets it in
one or more arcs. The arcs are found by sampling the degree of freedom every ``STEP`` degrees
with the limits' own inside test (strict: no tolerance band) and bisecting each edge to
``EDGE`` degrees, so every value returned passes the inside test that refuses edits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.model.limits import DOF_NAMES
from aohm.model.pose import joint_limit_mask
from aohm.model.skeleton import Skeleton

STEP = 0.25  # degrees between samples along the degree of freedom
EDGE = 1e-7  # degrees: how close a boundary is found (on its inside)


def domain(skeleton: Skeleton, joint: int, dof: int) -> tuple[float, float]:
    """Where the degree of freedom's values are written: θ in [0, 180]; φ and ψ on their range
    (a non-periodic one) or a full turn centred on it."""
    rng = skeleton.limits[joint].ranges[dof]
    if dof == 0:
        lo, hi = 0.0, 180.0
        if rng is not None:
            lo, hi = max(lo, rng.lo), min(hi, rng.hi)
        return lo, hi
    if rng is not None and not rng.periodic:
        return float(rng.lo), float(rng.hi)
    centre = 0.0 if rng is None else (rng.lo + rng.hi) / 2
    return centre - 180.0, centre + 180.0


def _ok(skeleton, joint, state, dof, values) -> np.ndarray:
    states = np.repeat(np.asarray(state, float)[None], len(values), axis=0)
    states[:, dof] = values
    return joint_limit_mask(skeleton, joint, states, strict=True)


def _edge(skeleton, joint, state, dof, inside: float, outside: float) -> float:
    """The boundary between an inside and an outside value, on the inside: a few rounds of a
    fine sample of the bracket (one vectorised inside test each, not one per bisection step)."""
    for _ in range(8):
        if abs(outside - inside) <= EDGE:
            break
        xs = np.linspace(inside, outside, 34)
        ok = _ok(skeleton, joint, state, dof, xs)
        k = int(np.argmin(ok)) if not ok.all() else len(xs) - 1  # the first outside sample
        if k == 0:
            break
        inside, outside = float(xs[k - 1]), float(xs[k])
    return inside


def allowed_intervals(skeleton: Skeleton, joint: int, state, dof: int) -> list[tuple[float, float]]:
    """[(lo, hi)] in degrees: the values degree of freedom ``dof`` of ``joint`` may take with
    the other two as in ``state``; empty when none (the other two are themselves outside)."""
    if not skeleton.free[joint, dof]:
        rest = float(skeleton.rest_state[joint, dof])
        return [(rest, rest)] if _ok(skeleton, joint, state, dof, np.array([rest]))[0] else []
    lo, hi = domain(skeleton, joint, dof)
    n = max(int(np.ceil((hi - lo) / STEP)), 1)
    xs = np.linspace(lo, hi, n + 1)
    ok = _ok(skeleton, joint, state, dof, xs)
    if not ok.any():
        return []
    edges = np.flatnonzero(np.diff(ok.astype(np.int8)))
    starts = ([0] if ok[0] else []) + [int(e) + 1 for e in edges if not ok[e]]
    ends = [int(e) for e in edges if ok[e]] + ([n] if ok[-1] else [])
    out = []
    for s, e in zip(starts, ends):
        a = xs[s] if s == 0 else _edge(skeleton, joint, state, dof, xs[s], xs[s - 1])
        b = xs[e] if e == n else _edge(skeleton, joint, state, dof, xs[e], xs[e + 1])
        out.append((float(a), float(b)))
    if dof == 1 and len(out) > 1 and hi - lo >= 360.0 and ok[0] and ok[-1]:
        # φ round the circle: the arc through the domain's seam is one arc
        first, last = out[0], out[-1]
        out = [(last[0], first[1] + 360.0)] + out[1:-1]
    return sorted(out)


@dataclass
class Stop:
    """Where a value outside the limits stops, and what is allowed there."""

    value: float  # the nearest allowed value (degrees)
    asked: float  # what was asked for
    intervals: list[tuple[float, float]]  # allowed along the degree of freedom
    message: str


def _wrap_into(value: float, lo: float, hi: float) -> float:
    if hi - lo >= 360.0 - 1e-9:
        return lo + (value - lo) % 360.0
    return value


def _fmt(x: float) -> str:
    return f"{x:.4g}"


def describe(skeleton: Skeleton, joint: int, state, dof: int, intervals) -> str:
    """'allowed 0–20° at φ = 0°' (the other spherical angle named when a polygon makes the
    interval depend on it)."""
    if not intervals:
        text = "no value is allowed"
    else:
        text = "allowed " + ", ".join(f"{_fmt(a)}–{_fmt(b)}°" for a, b in intervals)
    if skeleton.limits[joint].polygon is not None and dof in (0, 1):
        other = 1 - dof
        text += f" at {DOF_NAMES[other]} = {_fmt(float(state[other]))}°"
    return text


def stop_at_limit(skeleton: Skeleton, joint: int, state, dof: int, value: float) -> Stop | None:
    """None when ``value`` is allowed for ``dof`` with the rest of ``state``; else the nearest
    allowed value along the degree of freedom, with the message the animator is shown."""
    state = np.asarray(state, float).copy()
    trial = state.copy()
    trial[dof] = value
    if joint_limit_mask(skeleton, joint, trial[None])[0]:
        return None
    ivs = allowed_intervals(skeleton, joint, state, dof)
    name = skeleton.names[joint]
    dof_name = DOF_NAMES[dof]
    if not ivs:
        return Stop(
            float(state[dof]),
            float(value),
            [],
            f"{name} {dof_name} cannot move here: {describe(skeleton, joint, state, dof, ivs)}",
        )
    lo, hi = domain(skeleton, joint, dof)
    v = _wrap_into(float(value), lo, hi)
    best, dist = None, np.inf
    for a, b in ivs:
        for shift in (-360.0, 0.0, 360.0) if dof else (0.0,):
            c = min(max(v + shift, a), b)
            d = abs(c - (v + shift))
            if d < dist:
                best, dist = c, d
    assert best is not None  # ivs is not empty: its first candidate is nearer than infinity
    if dof and skeleton.limits[joint].ranges[dof] is None and not (lo <= best <= hi):
        best = _wrap_into(best, lo, hi)
    msg = (
        f"{name} {dof_name} stops at {_fmt(best)}° here: {describe(skeleton, joint, state, dof, ivs)}"
        f" ({_fmt(float(value))}° is outside)"
    )
    return Stop(float(best), float(value), ivs, msg)


def drag_stop(
    skeleton: Skeleton, joint: int, state, dof: int, start: float, value: float, intervals=None
) -> Stop | None:
    """A drag of one degree of freedom from ``start`` (allowed) towards ``value``: None when
    the way there stays allowed, else where the drag stops — the boundary of the allowed arc it
    started in, on the side it went (a drag far past a ψ limit stops at that limit, not at the
    other end of the circle, as :func:`stop_at_limit` would for a typed value). ``intervals``:
    :func:`allowed_intervals` for ``state``, when the caller keeps them for the whole drag."""
    ivs = allowed_intervals(skeleton, joint, state, dof) if intervals is None else intervals
    name, dof_name = skeleton.names[joint], DOF_NAMES[dof]
    shifts = (-360.0, 0.0, 360.0) if dof else (0.0,)
    home = [(a + s, b + s) for a, b in ivs for s in shifts if a + s - EDGE <= start <= b + s + EDGE]
    if not home:
        return stop_at_limit(skeleton, joint, state, dof, value)
    a, b = home[0]
    if a <= value <= b:
        return None
    best = b if value > b else a
    msg = (
        f"{name} {dof_name} stops at {_fmt(best)}° here: {describe(skeleton, joint, state, dof, ivs)}"
        f" ({_fmt(float(value))}° is outside)"
    )
    return Stop(float(best), float(value), ivs, msg)
