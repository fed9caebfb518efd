"""Rotating a joint in anatomical terms (flexion, abduction, rotation: aohm.model.anatomy),
the panel's sliders and boxes and `rotate LHIP flexion to 30`.

One axis moves and the joint's other anatomical axes are held; the state stored is still
(θ, φ, ψ), and the limits are the joint's own (thesis section 2.3, Fig. 2.7c). The values an
axis may take with the others held are found as :mod:`aohm.editor.dof_limits` finds them
along θ, φ or ψ: sampled every ``STEP`` degrees with the limits' strict inside test, each edge
narrowed to ``EDGE`` degrees on its inside, so a value returned is one the joint accepts.
"""

from __future__ import annotations

import numpy as np

from aohm.editor.commands import PoseEdit
from aohm.editor.dof_limits import Stop
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.policy import MAX_ANGLE
from aohm.kinematics.support import ground
from aohm.model.anatomy import anatomical, convention, reading, set_axis, states_from_anatomical
from aohm.model.pose import check_state, joint_limit_mask
from aohm.model.skeleton import Skeleton

STEP = 0.5  # degrees between samples along the axis
EDGE = 1e-7  # degrees: how close a boundary is found (on its inside)


def axis_domain(skeleton: Skeleton, joint: int, word: str) -> tuple[float, float]:
    """Where the axis's values are written: the middle angle of a Cardan sequence and the second
    of a direction within ±90°, the others within ±180°."""
    c = reading(skeleton, joint)
    k = c.words.index(word)
    middle = (c.kind == "cardan" and c.present[k] == 1) or (c.kind == "direction" and k == 1)
    return (-90.0, 90.0) if middle else (-180.0, 180.0)


def _periodic(c, k: int) -> bool:
    """Does the axis go round the circle? Not the middle angle (±90°), nor a shoulder's swing
    components, whose ±180° is the arm straight overhead, the one place the reading locks."""
    if c.kind == "swing":
        return c.present[k] == 2
    return not ((c.kind == "cardan" and c.present[k] == 1) or (c.kind == "direction" and k == 1))


def _ok_many(skeleton, joint, values, ks, xs) -> np.ndarray:
    """Inside the limits? For each row i, ``values`` with axis ks[i] set to xs[i] (one batch)."""
    v = np.repeat(np.asarray(values, float)[None], len(xs), axis=0)
    v[np.arange(len(xs)), ks] = xs
    return joint_limit_mask(skeleton, joint, states_from_anatomical(skeleton, joint, v), strict=True)


def _edges(skeleton, joint, values, brackets) -> list[float]:
    """The boundary inside each (axis, inside, outside) bracket, on its inside: a few rounds of
    a fine sample of every bracket at once (one vectorised inside test per round)."""
    ks = np.array([b[0] for b in brackets], int)
    inside = np.array([b[1] for b in brackets], float)
    outside = np.array([b[2] for b in brackets], float)
    n = 34
    for _ in range(8):
        if np.all(np.abs(outside - inside) <= EDGE):
            break
        xs = inside[:, None] + (outside - inside)[:, None] * np.linspace(0.0, 1.0, n)[None]
        ok = _ok_many(skeleton, joint, values, np.repeat(ks, n), xs.ravel()).reshape(len(ks), n)
        ok[:, 0] = True  # the inside end is inside
        first_out = np.where(ok.all(axis=1), n - 1, np.argmin(ok, axis=1))
        rows = np.arange(len(ks))
        inside, outside = xs[rows, first_out - 1], xs[rows, first_out]
    return [float(x) for x in inside]


def all_allowed_intervals(skeleton: Skeleton, joint: int, state) -> dict[str, list[tuple[float, float]]]:
    """{axis: [(lo, hi)] degrees}: the values each anatomical axis of ``joint`` may take with
    its other axes as in ``state`` (θ, φ, ψ); an empty list where none. All axes in one batch:
    the panel shows every axis's interval after each edit."""
    c = reading(skeleton, joint)
    values = anatomical(skeleton, joint, state)
    grids, runs = [], []
    for word in c.words:
        lo, hi = axis_domain(skeleton, joint, word)
        n = max(int(np.ceil((hi - lo) / STEP)), 1)
        grids.append(np.linspace(lo, hi, n + 1))
    ks = np.concatenate([np.full(len(g), k) for k, g in enumerate(grids)])
    ok_all = _ok_many(skeleton, joint, values, ks, np.concatenate(grids))
    brackets: list = []
    start = 0
    for k, xs in enumerate(grids):
        ok = ok_all[start : start + len(xs)]
        start += len(xs)
        n = len(xs) - 1
        edges = np.flatnonzero(np.diff(ok.astype(np.int8)))
        starts = ([0] if ok[0] else []) + [int(e) + 1 for e in edges if not ok[e]]
        ends = [int(e) for e in edges if ok[e]] + ([n] if ok[-1] else [])
        pairs = []
        for s_, e_ in zip(starts, ends):
            a = xs[s_] if s_ == 0 else len(brackets)
            if s_ != 0:
                brackets.append((k, xs[s_], xs[s_ - 1]))
            b = xs[e_] if e_ == n else len(brackets)
            if e_ != n:
                brackets.append((k, xs[e_], xs[e_ + 1]))
            pairs.append((s_ == 0, a, e_ == n, b))
        runs.append((ok, pairs))
    found = _edges(skeleton, joint, values, brackets) if brackets else []
    out = {}
    for k, (ok, pairs) in enumerate(runs):
        ivs = [
            (float(a) if a_fixed else found[a], float(b) if b_fixed else found[b]) for a_fixed, a, b_fixed, b in pairs
        ]
        if len(ivs) > 1 and _periodic(c, k) and ok[0] and ok[-1]:
            first, last = ivs[0], ivs[-1]  # round the circle: one arc through ±180°
            ivs = [(last[0], first[1] + 360.0)] + ivs[1:-1]
        out[c.words[k]] = sorted(ivs)
    return out


def allowed_intervals(skeleton: Skeleton, joint: int, state, word: str) -> list[tuple[float, float]]:
    """[(lo, hi)] degrees: the values anatomical axis ``word`` of ``joint`` may take with its
    other anatomical axes as in ``state`` (θ, φ, ψ); empty when none."""
    return all_allowed_intervals(skeleton, joint, state)[word]


def interval_around(intervals, value: float) -> tuple[float, float] | None:
    """The allowed interval that holds ``value`` (or the nearest one): what a slider spans."""
    if not intervals:
        return None
    return min(
        intervals, key=lambda ab: 0.0 if ab[0] <= value <= ab[1] else min(abs(value - ab[0]), abs(value - ab[1]))
    )


def _fmt(x: float) -> str:
    """Degrees as the panel shows them: to 0.01°, no "-0" and no 1e-17."""
    return f"{round(float(x), 2) + 0.0:g}"


def describe(skeleton: Skeleton, joint: int, state, word: str, intervals) -> str:
    """'allowed -25–120° at abduction 0°, rotation 0°' (the axes held named with their values)."""
    text = (
        ("allowed " + ", ".join(f"{_fmt(a)}–{_fmt(b)}°" for a, b in intervals)) if intervals else "no value is allowed"
    )
    c = reading(skeleton, joint)
    values = anatomical(skeleton, joint, state)
    held = [f"{w} {_fmt(float(v))}°" for w, v in zip(c.words, values) if w != word]
    return text + (f" at {', '.join(held)}" if held else "")


def stop_along(skeleton: Skeleton, joint: int, state, word: str, value: float) -> Stop | None:
    """None when ``value`` is allowed for ``word`` with the other axes held; else the nearest
    allowed value along the axis, with the message the sliders give."""
    trial = set_axis(skeleton, joint, state, word, value)
    if joint_limit_mask(skeleton, joint, trial[None])[0]:
        return None
    ivs = allowed_intervals(skeleton, joint, state, word)
    name = skeleton.names[joint]
    if not ivs:
        current = float(anatomical(skeleton, joint, state)[reading(skeleton, joint).words.index(word)])
        return Stop(
            current, float(value), [], f"{name} {word} cannot move here: {describe(skeleton, joint, state, word, ivs)}"
        )
    c = reading(skeleton, joint)
    wraps = _periodic(c, c.words.index(word))
    best, dist = float(value), np.inf  # (ivs is not empty: a nearer value replaces it)
    for a, b in ivs:
        for shift in (-360.0, 0.0, 360.0) if wraps else (0.0,):
            x = min(max(value + shift, a), b)
            d = abs(x - (value + shift))
            if d < dist:
                best, dist = x, d
    msg = (
        f"{name} {word} stops at {_fmt(best)}° here: {describe(skeleton, joint, state, word, ivs)}"
        f" ({_fmt(float(value))}° is outside)"
    )
    return Stop(float(best), float(value), ivs, msg)


class RotateAnatomical(PoseEdit):
    """ROTATE in anatomical terms: set one anatomical axis of one joint, the others held."""

    def __init__(self, session: Session, joint, word: str, value: float, gesture=None, stop_at_limit: bool = False):
        """``stop_at_limit`` (the panel): a value outside the limits stops at the boundary with a
        note (``stopped``); without it a value outside is refused (LimitViolation)."""
        sk = session.skeleton
        j = session._joint(joint)
        c = convention(sk, j)
        if c is None:
            raise AohmError(f"{sk.names[j]} has no anatomical axes (only θ, φ, ψ)")
        if word not in c.words:
            raise AohmError(f"{sk.names[j]} has no {word}: its anatomical axes are {', '.join(c.words)}")
        value = float(value)
        if not abs(value) <= MAX_ANGLE:
            raise AohmError(f"{sk.names[j]}: {word} = {value:g}° is not a number within ±{MAX_ANGLE:g}°")
        pose = session.pose.copy()
        state = pose.angles[j].copy()
        self.stopped = stop_along(sk, j, state, word, value) if stop_at_limit else None
        if self.stopped is not None:
            value = self.stopped.value
        new = set_axis(sk, j, state, word, value)
        check_state(sk, j, new)  # LimitViolation: refused, nothing changed
        pose.angles[j] = np.where(sk.free[j], new, sk.rest_state[j])
        if getattr(session, "keep_support", False):
            pose = ground(sk, session.pose, pose)
        self.joint, self.word, self.value = j, word, value
        self.merge_part = (j, word)
        super().__init__(session, pose, f"rotate {sk.names[j]} {word} to {value:.4g}°", gesture)
        if self.stopped is not None:
            self.notes.append(self.stopped.message)
