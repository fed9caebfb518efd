"""Stage 2 (thesis section 3.2.2, and beyond it): contacts held still, feet kept on the floor.

Per gap between two key-frames, after stage 1:

1. **Contacts.** A hand or a foot (``aohm.interp.contacts``) whose end is within a tolerance
   (1 cm) at both keys is held on the line between its two key positions, with zero slide. The
   body moves as stage 1 moved it and each held limb is solved by reach. (The thesis instead
   translates the body to hold a single planted effector; with the root on its own spline,
   reach keeps the motion closer to the real thing — on captures with keys every 5 frames,
   0.41× the slerp baseline's error against 0.67× with the translation.) The ankle (wrist)
   travels on the sphere about the contact point (radius: the frame's own ankle-to-end
   distance; its direction slerped between the keys), so a foot that changes orientation turns
   about its contact point; the knee (elbow) keeps the side it bends towards in the stage 1
   pose (a pole target, well defined even for a straight leg, where the swivel angle is not);
   the ankle then turns the foot back onto the contact point. Where the legs cannot reach
   because the body moved too far from the feet, the root is first lowered just enough (the
   classic fix; reported in cm).
   A limb whose end already is where it must be is not touched: equal keys give equal frames.
2. **The floor** (y = 0 unless told otherwise). In a gap where a contact is held, a swing foot
   that would dip under the floor is lifted by its own leg's reach. In a gap with no held
   contact, the body is moved vertically: where both keys have a foot on the floor (within the
   tolerance) the lowest foot point is kept on it — support passes from one foot to the other
   and the body never floats — and elsewhere (a jump) it is only raised out of the floor.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.interp.angles import nearest_swing
from aohm.interp.contacts import Contact, contacts, describe, held
from aohm.interp.legs import Leg, leg_pose, legs, turn_foot, two_bone
from aohm.interp.spherical import slerp_unit
from aohm.interp.timing import Timing
from aohm.kinematics.fk import forward
from aohm.kinematics.reach import reach_batch
from aohm.model.limits import nearest_branch
from aohm.model.pose import into_limits, joint_limit_mask
from aohm.model.rotation import joint_rotation, polar_angles
from aohm.model.skeleton import Skeleton
from aohm.policy import CONTACT_TOLERANCE

#: World up (docs/design.md section 3: Y up); the root is lowered and raised along it.
UP = 1
#: A limb whose end is this close (cm) to where it must be is left as it is.
ALREADY_THERE = 1e-9
#: A leg lowered to full stretch keeps this fraction of its length in hand.
STRETCH_MARGIN = 1e-9
#: Rounds of moving an end joint that stopped at its limit so the end still lands on its contact.
SETTLE_ROUNDS = 10
#: A knee within this of 0° (degrees) at both keys of a gap is a straight leg kept straight.
STRAIGHT_KNEE = 1e-6
#: Knee (elbow) flexion used to read which side a limb bends towards (degrees).
PROBE_FLEX = 60.0


@dataclass
class StageTwo:
    planted: list[tuple[str, ...]]          # per gap: the contacts held ("left foot", ...)
    rule: list[str]                         # per gap: what ran (see ``_rule``)
    foot_slide_cm: np.ndarray               # (G,) largest distance of a held contact off its line
    corrected: list[tuple[int, int]] = field(default_factory=list)   # (0-based frame, joint) clamped
    root_lowered_cm: np.ndarray | None = None   # (G,) most the root was lowered for the legs to reach
    lowered_frames: list[int] = field(default_factory=list)          # 0-based frames lowered
    lifted_frames: list[int] = field(default_factory=list)           # swing foot lifted off the floor
    grounded_frames: list[int] = field(default_factory=list)         # body moved to the floor

    def words(self, g: int) -> str:
        """What gap g's stage 2 did, as the animator would say it."""
        if self.planted[g]:
            return describe(list(self.planted[g]))
        return {"grounded": "a foot kept on the floor", "raised": "kept above the floor",
                "root": "body moved as the keys move it", "still": "nothing moves"}.get(self.rule[g], self.rule[g])


def _rule(n_held: int, grounded: bool, root_moved: bool) -> str:
    if n_held:
        return "contacts"
    if grounded:
        return "grounded"
    return "root" if root_moved else "still"


def _at(shifts, rows):
    """The sliding joints' shifts of frames ``rows`` (None when the figure has none)."""
    return None if shifts is None else shifts[rows]


def plant(skeleton: Skeleton, timing: Timing, roots: np.ndarray, angles: np.ndarray,
          tolerance: float = CONTACT_TOLERANCE, inbetween: np.ndarray | None = None,
          lower_root: bool = True, floor: float | None = 0.0, shifts: np.ndarray | None = None) -> StageTwo:
    """Apply stage 2 to the output arrays in place (roots (F, 3), angles (F, J, 3)).

    ``floor``: the floor height (cm), or None for no floor rule. ``shifts`` (F, J, 3): how the
    film's sliding joints (a capture's hips under a still root, ...) are moved in each frame;
    stage 2 reads them, it does not change them."""
    g = len(timing.counts)
    kf = timing.key_frames
    key_posed = forward(skeleton, roots[kf], angles[kf], _at(shifts, kf))
    eff_keys = key_posed.effectors                                  # (K, E, 3)
    cands = contacts(skeleton)
    hold = held(eff_keys, cands, tolerance)                         # (G, C)
    n_held = hold.sum(axis=1)
    root_moved = np.linalg.norm(roots[kf[1:]] - roots[kf[:-1]], axis=-1) > 0
    inb = ~timing.is_key if inbetween is None else inbetween
    pair = legs(skeleton)
    key_low = _lowest(skeleton, pair, roots[kf], angles[kf], shifts=_at(shifts, kf)) \
        if pair is not None and floor is not None else None
    grounded = np.zeros(g, bool) if key_low is None else \
        (np.abs(key_low[:-1] - floor) <= tolerance) & (np.abs(key_low[1:] - floor) <= tolerance)
    result = StageTwo([tuple(c.name for c, h in zip(cands, hold[i]) if h) for i in range(g)],
                      [_rule(int(n_held[i]), bool(grounded[i]), bool(root_moved[i])) for i in range(g)],
                      np.zeros(g), root_lowered_cm=np.zeros(g))
    target = _contact_targets(eff_keys, cands, timing)              # (F, C, 3) on the key line

    # --- held contacts: each held limb by reach, the root lowered where the legs fall short ----
    rows = np.flatnonzero((n_held[timing.gap] > 0) & inb)
    _hold_contacts(skeleton, timing, roots, angles, rows, hold, cands, key_posed, eff_keys, target,
                   result, lower_root, shifts, tolerance)

    if pair is not None and floor is not None:
        before = angles.copy()
        under = _keep_floor(skeleton, timing, roots, angles, inb, pair, cands, hold, grounded, key_low,
                            floor, result, shifts)
        # a swing foot its leg could not lift out of the floor (a knee at its limit: the back leg
        # of a kneel swung forward into a crouch): the body rises over the gap, smoothly, by what
        # is left, the held limbs reach down again to their contacts, and the floor pass runs
        # again on the gap as it was (its lifts, made where the leg could reach and not where it
        # could not, would pop)
        rows = np.flatnonzero(under > ALREADY_THERE)
        if len(rows):
            rows = np.flatnonzero(np.isin(timing.gap, timing.gap[rows]) & inb)
            rise = smooth_lift(under[rows], rows, timing)
            angles[rows] = before[rows]
            roots[rows, UP] += rise
            _hold_contacts(skeleton, timing, roots, angles, rows, hold, cands, key_posed, eff_keys, target,
                           result, False, shifts, tolerance)
            lifted = set(result.lifted_frames) | {int(f) for f in rows[rise > 0]}
            grounded_frames = list(result.grounded_frames)
            _keep_floor(skeleton, timing, roots, angles, inb & np.isin(np.arange(timing.frames), rows), pair,
                        cands, hold, grounded, key_low, floor, result, shifts)
            result.lifted_frames = sorted(lifted | set(result.lifted_frames))
            result.grounded_frames = grounded_frames
    return result


def _hold_contacts(skeleton, timing, roots, angles, rows, hold, cands, key_posed, eff_keys, target,
                   result: StageTwo, lower_root: bool, shifts=None, tolerance: float = CONTACT_TOLERANCE) -> None:
    """Hold the contacts of the frames ``rows`` (in gaps with a held contact), in place."""
    if not len(rows):
        return
    kf = timing.key_frames
    gaps = timing.gap[rows]
    in_gap = hold[gaps]                                           # (R, C)
    goals = {}
    for k, cand in enumerate(cands):
        sel = in_gap[:, k]
        if sel.any():
            lp = leg_pose(skeleton, cand.limb, roots[rows[sel]], angles[rows[sel]], _at(shifts, rows[sel]))
            goals[k] = (sel, lp, _end_goals(cand.limb, lp, gaps[sel], timing.u[rows[sel]],
                                            key_posed, eff_keys, target[rows[sel], k], tolerance))
    if lower_root:
        # a held leg straight at both keys stays straight: the body rises and falls on it
        # (stand → JUMP-TAKEOFF: the heels come up under a rising body) instead of the knee
        # bending a little and straightening again, which pops (acos near a straight leg)
        key_knee = angles[kf][:, [cands[k].limb.middle for k in goals], 0]          # (K, L)
        straight = (np.abs(key_knee[:-1]) <= STRAIGHT_KNEE) & (np.abs(key_knee[1:]) <= STRAIGHT_KNEE)
        drop = _root_drop([(cands[k].limb, sel, lp, gl, straight[gaps[sel], i])
                           for i, (k, (sel, lp, gl)) in enumerate(goals.items()) if cands[k].foot], len(rows))
        roots[rows, UP] -= drop
        np.maximum.at(result.root_lowered_cm, gaps, drop)
        result.lowered_frames = [int(f) for f in rows[drop > 0]]
    for k, (sel, _, gl) in goals.items():
        miss = np.zeros(int(sel.sum()))
        result.corrected += hold_limb(skeleton, roots, angles, rows[sel], cands[k].limb, gl,
                                      target[rows[sel], k], misses=miss, shifts=shifts)
        # the slide that remains: how far the held end is from its line between the keys
        np.maximum.at(result.foot_slide_cm, gaps[sel], miss)


def _contact_targets(eff_keys: np.ndarray, cands, timing: Timing) -> np.ndarray:
    """(F, C, 3): where each candidate is held in each frame — on the line between its two key
    positions (they differ by at most the tolerance), so nothing jumps at the second key."""
    if not cands:
        return np.zeros((timing.frames, 0, 3))
    e = np.array([c.effector for c in cands])
    p = eff_keys[:, e]
    u = timing.u[:, None, None]
    return p[timing.gap] + u * (p[timing.gap + 1] - p[timing.gap])


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _end_goals(limb: Leg, posed, gaps, u, key_posed, eff_keys, contact, tolerance: float):
    """Where the ankle (wrist) goes: on the sphere about the contact point, its direction
    slerped between the two keys' and its radius the frame's own ankle-to-end distance (the
    joints below the ankle are interpolated by stage 1 and not changed here)."""
    d0 = _unit(key_posed.positions[gaps, limb.end] - eff_keys[gaps, limb.effector])
    d1 = _unit(key_posed.positions[gaps + 1, limb.end] - eff_keys[gaps + 1, limb.effector])
    r = np.linalg.norm(posed.effector - posed.positions[:, limb.at(limb.end)], axis=-1)
    d = slerp_unit(d0, d1, u)
    if not limb.analytic:
        # a capture's free leg: the point of that sphere nearest stage 1's own ankle where stage 1
        # already holds the contact within half the tolerance, fading to the slerp at the
        # tolerance: it keeps the captured roll of the foot (the slerp's even pace moved the
        # walk's straight knee 1.7 cm for a 0.2 cm ankle change)
        with np.errstate(invalid="ignore", divide="ignore"):     # an ankle on its contact: NaN
            own = _unit(posed.positions[:, limb.at(limb.end)] - contact)
        near = np.clip(2.0 - 2.0 * np.linalg.norm(posed.effector - contact, axis=-1) / tolerance, 0.0, 1.0)
        d = np.where(np.isfinite(own), slerp_unit(d, own, near), d)
    return contact + r[:, None] * d


def _root_drop(legs_goals, n: int) -> np.ndarray:
    """(n,) cm to lower the root (negative: to raise it) so every held leg's ankle goal is within
    the leg's reach, and a leg kept straight (straight at both keys) is at full stretch.

    Lowering by Δ moves each hip by −Δ·up and turns nothing, so leg i reaches when
    h² + (w_y + Δ)² ≤ R², w = goal − hip, h its horizontal part: Δ ≥ −w_y − √(R² − h²).
    Only goals beyond the leg's reach lower it (a straight leg already where it must be stays
    as it is). A goal further than R horizontally cannot be reached by lowering; the hip then
    comes down to the goal's height at most (closest), and the rest is foot slide. Where every
    held leg is kept straight, the root goes to the height where the one that needs it lowest
    is at full stretch, raised if need be (the others bend as little as they must)."""
    need = np.zeros(n)
    kept = np.zeros(n, bool)
    exact = np.full(n, -np.inf)
    bent = np.zeros(n, bool)
    for leg, sel, lp, goal, straight in legs_goals:
        w = goal - lp.positions[:, leg.at(leg.upper)]
        r = leg.max_reach * (1.0 - STRETCH_MARGIN)
        there = np.linalg.norm(lp.positions[:, leg.at(leg.end)] - goal, axis=-1) <= ALREADY_THERE
        far = (np.linalg.norm(w, axis=-1) > r) & ~there
        wy = w[:, UP]
        h2 = np.sum(w * w, axis=-1) - wy * wy
        fits = h2 <= r * r
        delta = np.where(fits, -wy - np.sqrt(np.maximum(r * r - h2, 0.0)), -wy)
        need[sel] = np.maximum(need[sel], np.where(far, delta, 0.0))
        idx = np.flatnonzero(sel)
        keep = np.asarray(straight, bool) & fits & ~there
        kept[idx[keep]] = True
        exact[idx] = np.maximum(exact[idx], np.where(fits, delta, -np.inf))
        bent[idx[~np.asarray(straight, bool)]] = True
    out = np.maximum(need, 0.0)
    raise_ = kept & ~bent & np.isfinite(exact)
    out[raise_] = exact[raise_]
    return out


def bend_poles(sk: Skeleton, limb: Leg, roots, angles, shifts=None) -> np.ndarray:
    """Pole targets (N, 3) naming each pose's own swivel: a point on the side the knee (elbow)
    pokes out to, read with the hip's rotation as it is and the knee bent to PROBE_FLEX — so a
    straight leg, whose swivel angle is undefined, still names the side it bends to."""
    a = np.array(angles, float)
    cur = a[:, limb.middle, 0]
    lim = sk.limits[limb.middle].theta
    positive = lim is None or lim.hi > 0
    sign = np.where(cur < 0, -1.0, np.where(cur > 0, 1.0, 1.0 if positive else -1.0))
    a[:, limb.middle, 0] = sign * PROBE_FLEX
    lp = leg_pose(sk, limb, roots, a, shifts)
    hip = lp.positions[:, limb.at(limb.upper)]
    knee = lp.positions[:, limb.at(limb.middle)] - hip
    line = _unit(lp.positions[:, limb.at(limb.end)] - hip)
    poke = knee - np.sum(knee * line, axis=-1, keepdims=True) * line
    return hip + 100.0 * _unit(poke)


def hold_limb(skeleton, roots, angles, rows, limb: Leg, goals, contact, swivel=None, misses=None, shifts=None):
    """Put limb's end joint on ``goals`` and turn its end segment back onto ``contact``, for
    the frames ``rows`` where it is not already there (in place in ``angles``); returns the
    (frame, joint) states that stopped at a limit. A frame that already meets both is left
    exactly as it is, whatever the swivel policy (None: the frame's own bend side, see
    :func:`bend_poles`; else anything ``reach_batch`` takes). ``misses`` (len(rows),), when
    given, receives how far each frame's end is from its contact afterwards (cm). ``shifts``
    (F, J, 3): the film's sliding joints, as :func:`plant` takes them."""
    lp = leg_pose(skeleton, limb, roots[rows], angles[rows], _at(shifts, rows))
    miss0 = np.linalg.norm(lp.effector - contact, axis=-1)
    off = np.maximum(np.linalg.norm(lp.positions[:, limb.at(limb.end)] - goals, axis=-1), miss0)
    todo = off > ALREADY_THERE
    if misses is not None:
        misses[:] = miss0
    if not todo.any():
        return []
    picked = np.flatnonzero(todo)
    rows, goals, contact = rows[todo], goals[todo], contact[todo]
    corrected = reach_limb(skeleton, roots, angles, rows, limb, goals, contact, swivel, shifts)
    # Where the end joint stopped at its limit (an ankle that cannot bend further), the end
    # misses the contact: move the end joint by the miss, its state kept, so the end lands on
    # the contact and the foot turns about it instead (the heel comes up). A few rounds settle
    # the small change the new shank direction makes.
    for _ in range(SETTLE_ROUNDS):
        lp = leg_pose(skeleton, limb, roots[rows], angles[rows], _at(shifts, rows))
        miss = lp.effector - contact
        off = np.linalg.norm(miss, axis=-1) > ALREADY_THERE
        if not off.any():
            break
        r = rows[off]
        corrected += reach_limb(skeleton, roots, angles, r, limb,
                                 lp.positions[off, limb.at(limb.end)] - miss[off], None, swivel, shifts)
    if misses is not None:
        misses[picked] = np.linalg.norm(leg_pose(skeleton, limb, roots[rows], angles[rows],
                                                 _at(shifts, rows)).effector - contact, axis=-1)
    return corrected


def reach_limb(skeleton, roots, angles, rows, limb: Leg, goals, contact=None, swivel=None, shifts=None):
    """The reach itself, in place in ``angles`` for the frames ``rows``: ankle (wrist) on
    ``goals``; with ``contact``, the end joint turned so the limb's end lands there, else its
    state kept. Solved states are written on the frame's own branch (±θ, whole turns)."""
    sh = _at(shifts, rows)
    if not limb.analytic or (sh is not None and np.any(sh)):
        # a free limb (a capture's), or one whose chain slides: the two-bone solve on the
        # limb's own forward kinematics (the analytic reach assumes fixed offsets)
        solved, _ = two_bone(skeleton, limb, roots[rows], angles[rows], goals, sh)
        if contact is not None:
            solved = turn_foot(skeleton, limb, roots[rows], solved, contact, sh)
        corrected = _limb_inside(skeleton, limb, solved, angles[rows], rows)
        angles[rows] = solved
        return corrected
    if swivel is None:
        poles = bend_poles(skeleton, limb, roots[rows], angles[rows])
        swivel = poles if len(rows) != 1 else poles[0]
    solved, ok, _ = reach_batch(skeleton, roots[rows], angles[rows], skeleton.names[limb.end], goals,
                                swivel=swivel)
    ok = np.asarray(ok, bool)
    if not ok.any():
        return []
    rows, solved = rows[ok], np.array(solved)[ok]
    # the solver writes φ, ψ on the limit ranges' branch: put them back on the frame's own, so
    # the numbers run on without a whole turn between frames
    _same_branch(skeleton, limb, solved, angles[rows])
    if contact is not None:
        _turn_end(skeleton, limb, roots[rows], solved, contact[ok])
    corrected = _limb_inside(skeleton, limb, solved, angles[rows], rows)
    angles[rows] = solved
    return corrected


def _limb_inside(skeleton, limb: Leg, solved, anchors, rows) -> list[tuple[int, int]]:
    """The limb's own joints (the only ones a reach changes) brought inside their limits, in
    place in ``solved``, towards ``anchors``; returns the (frame, joint) states corrected."""
    out = []
    for j in (limb.upper, limb.middle, limb.end):
        bad = np.flatnonzero(~joint_limit_mask(skeleton, j, solved[:, j]))
        if len(bad):
            solved[bad, j] = into_limits(skeleton, j, solved[bad, j], anchors[bad, j])
            out += [(int(rows[b]), int(j)) for b in bad]
    return out


def _same_branch(skeleton, limb: Leg, solved, old) -> None:
    """The limb's solved states written like the frame's own (±θ, whole turns of φ, ψ)."""
    for j in (limb.upper, limb.middle):
        if skeleton.free[j, 1]:
            th, ph = nearest_swing(solved[:, j, 0], solved[:, j, 1], old[:, j, 0], old[:, j, 1])
            solved[:, j, 0], solved[:, j, 1] = th, ph
        solved[:, j, 2] = nearest_branch(solved[:, j, 2], old[:, j, 2])


def _turn_end(skeleton, limb: Leg, roots, solved, contact, shifts=None) -> None:
    """The end joint's segment direction (in its limit frame) pointed at ``contact``, in place."""
    end = limb.end
    posed = leg_pose(skeleton, limb, roots, solved, shifts)
    wp = posed.rotations[:, limb.at(limb.middle)]                   # the end joint's parent
    want = _unit(contact - posed.positions[:, limb.at(end)])
    local = np.einsum("ba,rcb,rc->ra", skeleton.limit_frames[end], wp, want)   # Lᵀ Wpᵀ d
    th, ph = np.degrees(polar_angles(local))
    if skeleton.free[end, 1]:
        state = solved[:, end]
        th, ph = nearest_swing(th, ph, state[:, 0], state[:, 1])
        solved[:, end, 0], solved[:, end, 1] = th, ph


# --- the floor -----------------------------------------------------------------------------------

def foot_points(sk: Skeleton, leg: Leg, roots, angles, shifts=None) -> np.ndarray:
    """(N, 2, 3): a foot's ankle joint and its end (the toe of the default figure)."""
    lp = leg_pose(sk, leg, roots, angles, shifts)
    return np.stack([lp.positions[:, leg.at(leg.end)], lp.effector], axis=1)


def _lowest(sk: Skeleton, pair, roots, angles, per_leg: bool = False, shifts=None) -> np.ndarray:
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
        k = f[ks][:, None]                                          # (K, 1) frames that are under
        rise = _smoothstep((f[None] - a) / np.maximum(k - a, 1e-12))
        fall = _smoothstep((b - f[None]) / np.maximum(b - k, 1e-12))
        bump = np.where(f[None] <= k, rise, fall)                   # (K, n)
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
    rise = np.clip(height - ankle[:, UP], -length, length)            # toe height over the ankle
    flat = v.copy()
    flat[:, UP] = 0.0
    n = np.linalg.norm(flat, axis=-1, keepdims=True)
    flat = np.where(n > 1e-9, flat / np.where(n > 1e-9, n, 1.0), 0.0)
    horizontal = np.sqrt(np.maximum(length ** 2 - rise ** 2, 0.0))
    target = ankle + flat * horizontal[:, None]
    target[:, UP] += rise
    solved = np.array(angles[rows])
    if leg.analytic:
        _turn_end(sk, leg, roots[rows], solved, target, _at(shifts, rows))
    else:   # a free ankle (a capture's): its end is not on its limit frame's z, turn the foot itself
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
    new[rows] = np.asarray(solved)[:, joint]      # rows lie inside their gaps: no run shares them
    fast_now, fast_new = _turn_speed_of(sk, joint, now), _turn_speed_of(sk, joint, new)
    out = []
    for g in gaps.tolist():
        lo, hi = int(key_frames[g]), int(key_frames[g + 1])    # the run's speeds: frames lo..hi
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


def _keep_floor(sk, timing, roots, angles, inb, pair, cands, hold, grounded, key_low, floor,
                result: StageTwo, shifts=None) -> np.ndarray:
    """The floor pass (the module's docstring, item 2), in place; returns (F,) how far a swing
    foot is still under the floor in each frame (0 where none is)."""
    gap = timing.gap
    under = np.zeros(timing.frames)
    anchored = hold.any(axis=1)                                     # (G,) a contact is held
    # the keys' own lowest foot points, interpolated: where the animator put a key under the
    # floor, the frames beside it may go as deep as it does (no jump back up at the key)
    key_line = key_low[gap] + timing.u * (key_low[gap + 1] - key_low[gap])
    floor_at = np.minimum(floor, key_line)                          # (F,)
    # gaps with nothing held: move the body vertically
    rows = np.flatnonzero(~anchored[gap] & inb)
    if len(rows):
        low = _lowest(sk, pair, roots[rows], angles[rows], shifts=_at(shifts, rows))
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
            result.corrected += _turn_foot_up(sk, leg, roots, angles, r, pts[tip], pts[tip, 1, UP] + need[tip],
                                              shifts, gap[r], timing.key_frames)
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
        for _ in range(4):      # what a reach could not lift that far: frame by frame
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


__all__ = ["StageTwo", "plant", "bend_poles", "hold_limb", "reach_limb", "foot_points",
           "Contact"]
