"""Stage 2 (thesis section 3.2.2): heuristics that keep a planted end-effector still.

Per gap between two key-frames:

* exactly one end-effector (hand, foot or head end) at the same world position in both keys:
  every inbetween is translated so that it stays exactly there (the thesis's heuristic);
* otherwise the body moves as stage 1 moved it: the root translation interpolated linearly
  (eq. 6 — stage 1 already interpolates the root with the joint parameters);
* beyond the thesis: when *both* feet are planted in both keys one translation cannot hold
  them, so each leg is solved by reach. The legs are found by structure (``aohm.interp.legs``:
  the two lowest end-effectors hanging below the root, each at the end of a hip–knee–ankle
  triple), so any figure qualifies — the default one, renamed joints, an imported capture.
  The ankle travels on the sphere about its planted point (radius = the frame's ankle-to-
  effector distance; a heel lift stays a rotation about the toe). Where a leg cannot reach
  that goal because the body moved too far from the feet, the root is first lowered just
  enough for both legs to reach (the classic fix; reported per gap in cm). The knee and hip
  then come from ``reach_batch`` (limited legs) or the two-bone solve (free legs), and the
  ankle turns the foot back to the planted point. What remains (still out of reach, ankle
  limits) is reported as foot slide in cm.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.kinematics.reach import reach_batch
from aohm.interp.angles import nearest_swing
from aohm.interp.legs import Leg, leg_pose, legs, turn_foot, two_bone
from aohm.interp.limits import bring_inside
from aohm.interp.timing import Timing
from aohm.kinematics.fk import forward
from aohm.model.rotation import polar_angles
from aohm.model.skeleton import Skeleton

#: End-effectors closer than this (cm) in two keys count as planted ("same coordinate values").
PLANT_TOLERANCE = 1e-3
#: A leg lowered to full stretch keeps this fraction of its length in hand, so the goal is
#: reached, not missed by rounding.
STRETCH_MARGIN = 1e-9
#: World up (DESIGN.md section 3: Y up); the root is lowered along it.
UP = 1


@dataclass
class StageTwo:
    planted: list[tuple[str, ...]]          # per gap: the effectors held still
    rule: list[str]                         # per gap: "one effector", "both feet", "root", "still"
    foot_slide_cm: np.ndarray               # (G,) largest remaining slide of a planted foot
    corrected: list[tuple[int, int]] = field(default_factory=list)   # (0-based frame, joint) clamped
    root_lowered_cm: np.ndarray | None = None   # (G,) most the root was lowered for the legs to reach
    lowered_frames: list[int] = field(default_factory=list)          # 0-based frames lowered


def plant(skeleton: Skeleton, timing: Timing, roots: np.ndarray, angles: np.ndarray,
          tolerance: float = PLANT_TOLERANCE, inbetween: np.ndarray | None = None,
          lower_root: bool = True) -> StageTwo:
    """Apply stage 2 to the output arrays in place (roots (F, 3), angles (F, J, 3))."""
    g = len(timing.counts)
    kf = timing.key_frames
    key_posed = forward(skeleton, roots[kf], angles[kf])
    eff_keys = key_posed.effectors                                  # (K, E, 3)
    still = np.linalg.norm(eff_keys[1:] - eff_keys[:-1], axis=-1) <= tolerance   # (G, E)
    root_moved = np.linalg.norm(roots[kf[1:]] - roots[kf[:-1]], axis=-1) > 0
    pair = legs(skeleton)
    foot = None if pair is None else np.array([leg.effector for leg in pair])
    both = still[:, foot].all(axis=1) if foot is not None else np.zeros(g, bool)
    one = (still.sum(axis=1) == 1) & ~both
    names = skeleton.effector_names
    planted = [tuple(names[e] for e in np.flatnonzero(still[i])) if (one[i] or both[i])
               else () for i in range(g)]
    if foot is not None:
        planted = [tuple(names[e] for e in foot) if both[i] else planted[i] for i in range(g)]
    rule = ["both feet" if both[i] else "one effector" if one[i] else "root" if root_moved[i]
            else "still" for i in range(g)]
    result = StageTwo(planted, rule, np.zeros(g), root_lowered_cm=np.zeros(g))
    inb = ~timing.is_key if inbetween is None else inbetween

    # --- one planted effector: translate each inbetween back onto it (the thesis) -----------
    frame_one = one[timing.gap] & inb
    if frame_one.any():
        which = np.argmax(still, axis=1)                            # the single planted effector
        rows = np.flatnonzero(frame_one)
        gaps = timing.gap[rows]
        e = which[gaps]
        posed = forward(skeleton, roots[rows], angles[rows])
        roots[rows] += eff_keys[gaps, e] - posed.effectors[np.arange(len(rows)), e]

    # --- both feet planted: leg reach ----------------------------------------------------------
    frame_both = both[timing.gap] & inb
    if frame_both.any():
        rows = np.flatnonzero(frame_both)
        gaps = timing.gap[rows]
        u = timing.u[rows]
        posed = [leg_pose(skeleton, leg, roots[rows], angles[rows]) for leg in pair]
        goals = [_ankle_goals(leg, lp, gaps, u, key_posed, eff_keys) for leg, lp in zip(pair, posed)]
        if lower_root:
            drop = _root_drop(pair, posed, goals)
            roots[rows, UP] -= drop
            np.maximum.at(result.root_lowered_cm, gaps, drop)
            result.lowered_frames = [int(f) for f in rows[drop > 0]]
        for leg, goal in zip(pair, goals):
            result.corrected += _plant_foot(skeleton, roots, angles, rows, gaps, leg,
                                            goal, eff_keys)
        ends = np.stack([leg_pose(skeleton, leg, roots[rows], angles[rows]).effector for leg in pair], axis=1)
        slide = np.linalg.norm(ends - eff_keys[gaps][:, foot], axis=-1).max(axis=1)
        np.maximum.at(result.foot_slide_cm, gaps, slide)
    return result


def _slerp_directions(v0, v1, u):
    dot = np.clip(np.sum(v0 * v1, axis=-1), -1.0, 1.0)
    omega = np.arccos(dot)
    so = np.sin(omega)
    near = so < 1e-9
    safe = np.where(near, 1.0, so)
    w0 = np.where(near, 1 - u, np.sin((1 - u) * omega) / safe)[:, None]
    w1 = np.where(near, u, np.sin(u * omega) / safe)[:, None]
    v = w0 * v0 + w1 * v1
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _ankle_goals(leg: Leg, posed, gaps, u, key_posed, eff_keys):
    """Where the ankle goes: on the sphere about the planted point, its direction slerped
    between the two keys' and its radius the frame's own ankle-to-effector distance (the foot's
    joints below the ankle are interpolated by stage 1 and not changed here)."""
    toe = eff_keys[gaps, leg.effector]
    d0 = _unit(key_posed.positions[gaps, leg.end] - toe)
    d1 = _unit(key_posed.positions[gaps + 1, leg.end] - toe)
    r = np.linalg.norm(posed.effector - posed.positions[:, leg.at(leg.end)], axis=-1)
    return toe + r[:, None] * _slerp_directions(d0, d1, u)


def _root_drop(pair, posed, goals) -> np.ndarray:
    """(R,) cm to lower the root so every leg's ankle goal is within the leg's reach.

    Lowering by Δ moves each hip by −Δ·up and turns nothing, so leg i reaches when
    h² + (w_y + Δ)² ≤ R², w = goal − hip, h its horizontal part: Δ ≥ −w_y − √(R² − h²).
    A goal further than R horizontally cannot be reached by lowering; the hip then comes
    down to the goal's height at most (closest), and the rest is foot slide."""
    need = np.zeros(len(goals[0]))
    for leg, lp, goal in zip(pair, posed, goals):
        w = goal - lp.positions[:, leg.at(leg.upper)]
        wy = w[:, UP]
        h2 = np.sum(w * w, axis=-1) - wy * wy
        r = leg.max_reach * (1.0 - STRETCH_MARGIN)
        fits = h2 <= r * r
        delta = np.where(fits, -wy - np.sqrt(np.maximum(r * r - h2, 0.0)), -wy)
        need = np.maximum(need, delta)
    return np.maximum(need, 0.0)


def _plant_foot(skeleton, roots, angles, rows, gaps, leg: Leg, goals, eff_keys):
    toe = eff_keys[gaps, leg.effector]                                # the planted point
    if not leg.analytic:
        solved, ok = two_bone(skeleton, leg, roots[rows], angles[rows], goals)
        solved = turn_foot(skeleton, leg, roots[rows], solved, toe)
        clamped = bring_inside(skeleton, solved, np.broadcast_to(angles[rows], solved.shape))
        angles[rows] = solved
        f, j = np.nonzero(clamped)
        return [(int(rows[a]), int(b)) for a, b in zip(f, j)]
    ankle = leg.end
    solved, ok, _ = reach_batch(skeleton, roots[rows], angles[rows], skeleton.names[ankle], goals)
    ok = np.asarray(ok, bool)
    if not ok.any():
        return []
    rows, solved, toe, goals = rows[ok], np.asarray(solved)[ok], toe[ok], goals[ok]
    # turn the foot back to its planted point: the ankle's segment direction in its limit frame
    posed = leg_pose(skeleton, leg, roots[rows], solved)
    wp = posed.rotations[:, leg.at(leg.middle)]                     # (R, 3, 3): the ankle's parent
    want = toe - posed.positions[:, leg.at(ankle)]
    want /= np.linalg.norm(want, axis=-1, keepdims=True)
    local = np.einsum("ba,rcb,rc->ra", skeleton.limit_frames[ankle], wp, want)   # Lᵀ Wpᵀ d
    th, ph = np.degrees(polar_angles(local))
    state = solved[:, ankle].copy()
    if skeleton.free[ankle, 1]:
        th, ph = nearest_swing(th, ph, state[:, 0], state[:, 1])
        state[:, 0], state[:, 1] = th, ph
    solved[:, ankle] = state
    anchors = np.broadcast_to(angles[rows], solved.shape)
    clamped = bring_inside(skeleton, solved, anchors)
    angles[rows] = solved
    f, j = np.nonzero(clamped)
    return [(int(rows[a]), int(b)) for a, b in zip(f, j)]
