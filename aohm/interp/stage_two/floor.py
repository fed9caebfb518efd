"""Stage 2, the floor (the package's docstring, item 2): a swing foot that would dip under the
floor lifted by its own leg, smoothly over its gap; in a gap with nothing held, the body moved
vertically so a foot stays on the floor, or only out of it."""

from __future__ import annotations

import numpy as np

from aohm.interp.legs import Leg, leg_pose, turn_foot
from aohm.interp.stage_two.hold import turn_end, reach_limb
from aohm.interp.stage_two.report import StageTwo
from aohm.interp.stage_two.terms import ALREADY_THERE, UP, shifts_at as _at
from aohm.interp.timing import Timing
from aohm.model.pose import joint_limit_mask
from aohm.model.rotation import joint_rotation
from aohm.model.skeleton import Skeleton


def foot_points(sk: Skeleton, leg: Leg, roots, angles, shifts=None) -> np.ndarray:
    """(N, 2, 3): a foot's ankle joint and its end (the toe of the default figure)."""
    lp = leg_pose(sk, leg, roots, angles, shifts)
    return np.stack([lp.positions[:, leg.at(leg.end)], lp.effector], axis=1)


def lowest(sk: Skeleton, pair, roots, angles, per_leg: bool = False, shifts=None) -> np.ndarray:
    """(N,) height of the lowest foot point; (N, 2) per leg with ``per_leg``."""
    low = np.stack([foot_points(sk, leg, roots, angles, shifts)[..., UP].min(axis=1) for leg in pair], axis=1)
    return low if per_leg else low.min(axis=1)


#: Frames over which a swing foot's lift out of the floor fades in and out.
LIFT_FALLOFF = 3


def _spread(depth: np.ndarray, rows: np.ndarray, gap: np.ndarray) -> np.ndarray:
    """Per-frame depths (R,) at output frames ``rows`` (ascending), each spread to the frames of
    the same gap around it: max over k of depth_k · (1 − |f − k| / LIFT_FALLOFF)."""
    out = depth.copy()
    for step in range(1, LIFT_FALLOFF):
        w = 1.0 - step / LIFT_FALLOFF
        for a, b in ((slice(step, None), slice(None, -step)), (slice(None, -step), slice(step, None))):
            ok = (rows[a] - rows[b] == (step if a.start else -step)) & (gap[rows[a]] == gap[rows[b]])
            out[a] = np.where(ok, np.maximum(out[a], w * depth[b]), out[a])
    return out


def _smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def smooth_lift(deficit: np.ndarray, rows: np.ndarray, timing: Timing) -> np.ndarray:
    """(R,) how far to lift a swing foot at output frames ``rows`` so that it clears the floor
    (``deficit`` (R,): how far each frame's foot is under it) and the lift rises and falls
    smoothly over the gap: the upper hull of one smoothstep bump per frame k, 0 at the gap's two
    keys and ``deficit_k`` at k. Lifting each frame by its own deficit instead starts and stops
    the lift within a frame, and the leg's joints pop there. Each frame is lifted at least by its deficit, so nothing stays under."""
    out = np.zeros(len(rows))
    gap = timing.gap[rows]
    for g in np.unique(gap[deficit > 0]):
        sel = np.flatnonzero(gap == g)
        a, b = float(timing.key_frames[g]), float(timing.key_frames[g + 1])
        f = rows[sel].astype(float)
        d = deficit[sel]
        ks = np.flatnonzero(d > 0)
        k = f[ks][:, None]  # (K, 1) frames that are under
        rise = _smoothstep((f[None] - a) / np.maximum(k - a, 1e-12))
        fall = _smoothstep((b - f[None]) / np.maximum(b - k, 1e-12))
        bump = np.where(f[None] <= k, rise, fall)  # (K, n)
        out[sel] = np.max(d[ks][:, None] * bump, axis=0)
    return out


def _turn_foot_up(sk, leg: Leg, roots, angles, rows, pts, height, shifts=None, gap=None, key_frames=None):
    """Turn the end segment about the ankle so its end comes up to ``height`` (R,), keeping its
    heading, in the gaps where the ankle's limits allow it in every frame that needs it (the
    others are left to the leg's reach). Turning the frames of one gap that allow it and not the
    others popped the ankle (38°/frame in STEP-RIGHT → KNEEL); a state pushed onto a non-convex
    limit polygon would jump from corner to corner between frames. Nothing is clamped, so it
    returns no corrections. ``gap`` (R,): each row's gap (None: all one gap); with ``key_frames``
    (the output index of each key), a gap the turn would make pop (:func:`_popping_gaps`) is
    not turned either."""
    ankle, toe = pts[:, 0], pts[:, 1]
    v = toe - ankle
    length = np.linalg.norm(v, axis=-1)
    rise = np.clip(height - ankle[:, UP], -length, length)  # toe height over the ankle
    flat = v.copy()
    flat[:, UP] = 0.0
    n = np.linalg.norm(flat, axis=-1, keepdims=True)
    flat = np.where(n > 1e-9, flat / np.where(n > 1e-9, n, 1.0), 0.0)
    horizontal = np.sqrt(np.maximum(length**2 - rise**2, 0.0))
    target = ankle + flat * horizontal[:, None]
    target[:, UP] += rise
    solved = np.array(angles[rows])
    if leg.analytic:
        turn_end(sk, leg, roots[rows], solved, target, _at(shifts, rows))
    else:  # a free ankle (a capture's): its end is not on its limit frame's z, turn the foot itself
        solved = turn_foot(sk, leg, roots[rows], solved, target, _at(shifts, rows))
    ok = joint_limit_mask(sk, leg.end, solved[:, leg.end])
    if gap is not None:
        ok &= ~np.isin(gap, gap[~ok])
        if key_frames is not None and ok.any():
            ok &= ~np.isin(gap, _popping_gaps(sk, leg.end, angles, rows[ok], solved[ok], gap[ok], key_frames))
    angles[rows[ok]] = solved[ok]
    return []


#: The lint's spike rule (``aohm.interp.check``): a frame turning more than this × both
#: neighbours' and more than SPIKE_MEDIAN × the gap's median + SPIKE_FLOOR_DEG is a pop.
SPIKE_NEIGHBOURS = 1.5
SPIKE_MEDIAN = 3.0
SPIKE_FLOOR_DEG = 2.0


def _popping_gaps(sk, joint: int, angles, rows, solved, gap, key_frames) -> np.ndarray:
    """The gaps in which putting ``solved`` (R, J, 3) at frames ``rows`` would make ``joint``
    pop by the lint's spike rule where stage 1 does not: a turn that flips the ankle from one
    side of straight to the other (stage 1 passing through a straight ankle, CROUCH → KNEEL:
    44°/frame). The leg lifts the foot there instead. The joint's turn speeds are worked out
    for the whole film at once (a gap's are its run of them), then counted gap by gap."""
    gaps = np.unique(gap)
    if not len(gaps):
        return np.zeros(0, int)
    now = np.asarray(angles)[:, joint]
    new = now.copy()
    new[rows] = np.asarray(solved)[:, joint]  # rows lie inside their gaps: no run shares them
    fast_now, fast_new = _turn_speed_of(sk, joint, now), _turn_speed_of(sk, joint, new)
    out = []
    for g in gaps.tolist():
        lo, hi = int(key_frames[g]), int(key_frames[g + 1])  # the run's speeds: frames lo..hi
        if _spikes(fast_new[lo:hi]) > _spikes(fast_now[lo:hi]):
            out.append(g)
    return np.array(out, int)


def _spikes(speed: np.ndarray) -> int:
    """How many frames of a gap's speeds (degrees a frame) the lint calls a pop."""
    if len(speed) < 3:
        return 0
    mid, nb = speed[1:-1], np.maximum(speed[:-2], speed[2:])
    return int(np.sum((mid > SPIKE_NEIGHBOURS * nb) & (mid > SPIKE_MEDIAN * np.median(speed) + SPIKE_FLOOR_DEG)))


def _turn_speed_of(sk, joint: int, states) -> np.ndarray:
    """Degrees a frame that one joint's local rotation turns between its consecutive states (N, 3)."""
    m = joint_rotation(sk, joint, states)
    chord = np.sqrt(np.sum((m[1:] - m[:-1]) ** 2, axis=(-2, -1))) / (2.0 * np.sqrt(2.0))
    return np.degrees(2.0 * np.arcsin(np.clip(chord, 0.0, 1.0)))


def keep_floor(
    sk, timing, roots, angles, inb, pair, cands, hold, grounded, key_low, floor, result: StageTwo, shifts=None
) -> np.ndarray:
    """The floor pass (the module's docstring, item 2), in place; returns (F,) how far a swing
    foot is still under the floor in each frame (0 where none is)."""
    gap = timing.gap
    under = np.zeros(timing.frames)
    anchored = hold.any(axis=1)  # (G,) a contact is held
    # the keys' own lowest foot points, interpolated: where the animator put a key under the
    # floor, the frames beside it may go as deep as it does (no jump back up at the key)
    key_line = key_low[gap] + timing.u * (key_low[gap + 1] - key_low[gap])
    floor_at = np.minimum(floor, key_line)  # (F,)
    # gaps with nothing held: move the body vertically
    rows = np.flatnonzero(~anchored[gap] & inb)
    if len(rows):
        low = lowest(sk, pair, roots[rows], angles[rows], shifts=_at(shifts, rows))
        g = gap[rows]
        shift = np.where(grounded[g], key_line[rows] - low, np.maximum(floor_at[rows] - low, 0.0))
        shift = np.where(np.abs(shift) > ALREADY_THERE, shift, 0.0)
        roots[rows, UP] += shift
        result.grounded_frames = [int(f) for f in rows[shift != 0]]
        raised = ~grounded & np.isin(np.arange(len(grounded)), g[shift != 0])
        for i in np.flatnonzero(raised):
            if result.rule[i] in ("root", "still"):
                result.rule[i] = "raised"
    # gaps with a held contact: a swing foot under the floor is lifted by its own leg
    foot_of = {c.effector: k for k, c in enumerate(cands) if c.foot}
    lifted: set[int] = set()
    for leg in pair:
        k = foot_of.get(leg.effector)
        swing = anchored[gap] & inb & (np.ones(len(gap), bool) if k is None else ~hold[gap, k])
        rows = np.flatnonzero(swing)
        if not len(rows):
            continue
        pts = foot_points(sk, leg, roots[rows], angles[rows], _at(shifts, rows))
        # how far each frame's toe must come up: its depth under the floor, spread to the
        # frames around it with a linear falloff, so the foot rolls up and back down smoothly
        # instead of snapping back the frame it clears the floor
        need = _spread(np.maximum(floor_at[rows] - pts[:, 1, UP], 0.0), rows, gap)
        tip = need > ALREADY_THERE
        if tip.any():
            r = rows[tip]
            lifted.update(int(f) for f in r)
            result.corrected += _turn_foot_up(
                sk, leg, roots, angles, r, pts[tip], pts[tip, 1, UP] + need[tip], shifts, gap[r], timing.key_frames
            )
            pts[tip] = foot_points(sk, leg, roots[r], angles[r], _at(shifts, r))
        # what is still under (an ankle at its limit, a low ankle): the leg lifts the ankle by
        # its reach, smoothly over the gap (see smooth_lift), the foot kept as stage 1 turns it
        deficit = np.maximum(floor_at[rows] - pts[..., UP].min(axis=1), 0.0)
        if (deficit > ALREADY_THERE).any():
            lift = smooth_lift(np.where(deficit > ALREADY_THERE, deficit, 0.0), rows, timing)
            up = lift > ALREADY_THERE
            lifted.update(int(f) for f in rows[up])
            goals = pts[up, 0].copy()
            goals[:, UP] += lift[up] + 1e-6
            result.corrected += reach_limb(sk, roots, angles, rows[up], leg, goals, shifts=shifts)
            pts[up] = foot_points(sk, leg, roots[rows[up]], angles[rows[up]], _at(shifts, rows[up]))
        for _ in range(4):  # what a reach could not lift that far: frame by frame
            deficit = floor_at[rows] - pts[..., UP].min(axis=1)
            low = deficit > ALREADY_THERE
            if not low.any():
                break
            lifted.update(int(f) for f in rows[low])
            goals = pts[low, 0].copy()
            goals[:, UP] += deficit[low] + 1e-6
            result.corrected += reach_limb(sk, roots, angles, rows[low], leg, goals, shifts=shifts)
            pts[low] = foot_points(sk, leg, roots[rows[low]], angles[rows[low]], _at(shifts, rows[low]))
        np.maximum.at(under, rows, np.maximum(floor_at[rows] - pts[..., UP].min(axis=1), 0.0))
    result.lifted_frames = sorted(lifted)
    return under


__all__ = ["foot_points", "smooth_lift"]
