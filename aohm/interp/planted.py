"""Stage 2 (thesis section 3.2.2): heuristics that keep a planted end-effector still.

Per gap between two key-frames:

* exactly one end-effector (hand, foot or head end) at the same world position in both keys:
  every inbetween is translated so that it stays exactly there (the thesis's heuristic);
* otherwise the body moves as stage 1 moved it: the root translation interpolated linearly
  (eq. 6 — stage 1 already interpolates the root with the joint parameters);
* beyond the thesis: when *both* feet are planted in both keys one translation cannot hold
  them, so each leg is solved by the reach solver. The ankle travels on the sphere about its
  planted toe (radius = foot length; a heel lift stays a rotation about the toe), the knee
  and hip come from ``reach_batch``, and the ankle then turns the foot back to the planted
  point. What remains (out of reach, ankle limits) is reported as foot slide in cm.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.interp.angles import nearest_swing
from aohm.interp.limits import bring_inside
from aohm.interp.reach import UNAVAILABLE, reach_solver
from aohm.interp.timing import Timing
from aohm.kinematics.fk import forward
from aohm.model.rotation import polar_angles
from aohm.model.skeleton import Skeleton

#: End-effectors closer than this (cm) in two keys count as planted ("same coordinate values").
PLANT_TOLERANCE = 1e-3
#: The joints whose end-effectors are the feet, for the both-feet rule.
FOOT_JOINTS = ("LANKLE", "RANKLE")


@dataclass
class StageTwo:
    planted: list[tuple[str, ...]]          # per gap: the effectors held still
    rule: list[str]                         # per gap: "one effector", "both feet", "root", "still"
    foot_slide_cm: np.ndarray               # (G,) largest remaining slide of a planted foot
    unavailable: list[str] = field(default_factory=list)
    corrected: list[tuple[int, int]] = field(default_factory=list)   # (0-based frame, joint) clamped


def feet(skeleton: Skeleton) -> np.ndarray | None:
    """Effector indices of the two feet, or None for a figure without them."""
    names = list(skeleton.effector_names)
    try:
        return np.array([names.index(f"{j}.end") for j in FOOT_JOINTS])
    except ValueError:
        return None


def plant(skeleton: Skeleton, timing: Timing, roots: np.ndarray, angles: np.ndarray,
          tolerance: float = PLANT_TOLERANCE, inbetween: np.ndarray | None = None) -> StageTwo:
    """Apply stage 2 to the output arrays in place (roots (F, 3), angles (F, J, 3))."""
    g = len(timing.counts)
    kf = timing.key_frames
    key_posed = forward(skeleton, roots[kf], angles[kf])
    eff_keys = key_posed.effectors                                  # (K, E, 3)
    still = np.linalg.norm(eff_keys[1:] - eff_keys[:-1], axis=-1) <= tolerance   # (G, E)
    root_moved = np.linalg.norm(roots[kf[1:]] - roots[kf[:-1]], axis=-1) > 0
    foot = feet(skeleton)
    both = still[:, foot].all(axis=1) if foot is not None else np.zeros(g, bool)
    one = (still.sum(axis=1) == 1) & ~both
    names = skeleton.effector_names
    planted = [tuple(names[e] for e in np.flatnonzero(still[i])) if (one[i] or both[i])
               else () for i in range(g)]
    if foot is not None:
        planted = [tuple(names[e] for e in foot) if both[i] else planted[i] for i in range(g)]
    rule = ["both feet" if both[i] else "one effector" if one[i] else "root" if root_moved[i]
            else "still" for i in range(g)]
    result = StageTwo(planted, rule, np.zeros(g))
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
        solver = reach_solver()
        if solver is None:
            result.unavailable.append(f"both feet planted: {UNAVAILABLE}; the inbetweens keep the "
                                      "linear root translation (eq. 6) and their feet slide")
        else:
            for e in foot:
                result.corrected += _plant_foot(skeleton, solver, roots, angles, rows, gaps,
                                                timing.u[rows], e, key_posed, eff_keys)
        posed = forward(skeleton, roots[rows], angles[rows])
        slide = np.linalg.norm(posed.effectors[:, foot] - eff_keys[gaps][:, foot], axis=-1).max(axis=1)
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


def _plant_foot(skeleton, solver, roots, angles, rows, gaps, u, e, key_posed, eff_keys):
    ankle = int(skeleton.effector_joints[e])
    toe = eff_keys[gaps, e]                                         # the planted point
    a0 = key_posed.positions[gaps, ankle]
    a1 = key_posed.positions[gaps + 1, ankle]
    r = np.linalg.norm(skeleton.effector_offsets[e])
    v = _slerp_directions((a0 - toe) / r, (a1 - toe) / r, u)
    goals = toe + r * v
    solved, ok, _ = solver(skeleton, roots[rows], angles[rows], skeleton.names[ankle], goals)
    ok = np.asarray(ok, bool)
    if not ok.any():
        return []
    rows, solved, toe, goals = rows[ok], np.asarray(solved)[ok], toe[ok], goals[ok]
    # turn the foot back to its planted point: the ankle's segment direction in its limit frame
    posed = forward(skeleton, roots[rows], solved)
    parent = skeleton.parents[ankle]
    wp = posed.rotations[:, parent]                                 # (R, 3, 3)
    want = toe - posed.positions[:, ankle]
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
