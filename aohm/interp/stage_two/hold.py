"""Stage 2, held contacts (the package's docstring, item 1): each hand or foot held at both keys
of a gap stays on the line between its key positions, its limb solved by reach, the root
lowered where the legs cannot reach their held feet."""

from __future__ import annotations

import numpy as np

from aohm.interp.angles import nearest_swing
from aohm.interp.legs import Leg, leg_pose, turn_foot, two_bone
from aohm.interp.spherical import slerp_unit
from aohm.interp.stage_two.report import StageTwo
from aohm.interp.stage_two.terms import ALREADY_THERE, UP, shifts_at as _at
from aohm.interp.timing import Timing
from aohm.kinematics.reach import reach_batch
from aohm.model.limits import nearest_branch
from aohm.model.pose import into_limits, joint_limit_mask
from aohm.model.rotation import polar_angles
from aohm.model.skeleton import Skeleton
from aohm.policy import CONTACT_TOLERANCE

#: A leg lowered to full stretch keeps this fraction of its length in hand.
STRETCH_MARGIN = 1e-9
#: Rounds of moving an end joint that stopped at its limit so the end still lands on its contact.
SETTLE_ROUNDS = 10
#: A knee within this of 0° (degrees) at both keys of a gap is a straight leg kept straight.
STRAIGHT_KNEE = 1e-6
#: Knee (elbow) flexion used to read which side a limb bends towards (degrees).
PROBE_FLEX = 60.0


def hold_contacts(
    skeleton,
    timing,
    roots,
    angles,
    rows,
    hold,
    cands,
    key_posed,
    eff_keys,
    target,
    result: StageTwo,
    lower_root: bool,
    shifts=None,
    tolerance: float = CONTACT_TOLERANCE,
) -> None:
    """Hold the contacts of the frames ``rows`` (in gaps with a held contact), in place."""
    if not len(rows):
        return
    kf = timing.key_frames
    gaps = timing.gap[rows]
    in_gap = hold[gaps]  # (R, C)
    goals = {}
    for k, cand in enumerate(cands):
        sel = in_gap[:, k]
        if sel.any():
            lp = leg_pose(skeleton, cand.limb, roots[rows[sel]], angles[rows[sel]], _at(shifts, rows[sel]))
            goals[k] = (
                sel,
                lp,
                _end_goals(
                    cand.limb, lp, gaps[sel], timing.u[rows[sel]], key_posed, eff_keys, target[rows[sel], k], tolerance
                ),
            )
    if lower_root:
        # a held leg straight at both keys stays straight: the body rises and falls on it
        # (stand → JUMP-TAKEOFF: the heels come up under a rising body) instead of the knee
        # bending a little and straightening again, which pops (acos near a straight leg)
        key_knee = angles[kf][:, [cands[k].limb.middle for k in goals], 0]  # (K, L)
        straight = (np.abs(key_knee[:-1]) <= STRAIGHT_KNEE) & (np.abs(key_knee[1:]) <= STRAIGHT_KNEE)
        drop = _root_drop(
            [
                (cands[k].limb, sel, lp, gl, straight[gaps[sel], i])
                for i, (k, (sel, lp, gl)) in enumerate(goals.items())
                if cands[k].foot
            ],
            len(rows),
        )
        roots[rows, UP] -= drop
        assert result.root_lowered_cm is not None  # made above, zeros per gap
        np.maximum.at(result.root_lowered_cm, gaps, drop)
        result.lowered_frames = [int(f) for f in rows[drop > 0]]
    for k, (sel, _, gl) in goals.items():
        miss = np.zeros(int(sel.sum()))
        result.corrected += hold_limb(
            skeleton, roots, angles, rows[sel], cands[k].limb, gl, target[rows[sel], k], misses=miss, shifts=shifts
        )
        # the slide that remains: how far the held end is from its line between the keys
        np.maximum.at(result.foot_slide_cm, gaps[sel], miss)


def contact_targets(eff_keys: np.ndarray, cands, timing: Timing) -> np.ndarray:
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
        with np.errstate(invalid="ignore", divide="ignore"):  # an ankle on its contact: NaN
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
    settled = False
    for _ in range(SETTLE_ROUNDS):
        lp = leg_pose(skeleton, limb, roots[rows], angles[rows], _at(shifts, rows))
        miss = lp.effector - contact
        off = np.linalg.norm(miss, axis=-1) > ALREADY_THERE
        if not off.any():
            settled = True  # ``lp`` is the limb as it now is
            break
        r = rows[off]
        corrected += reach_limb(
            skeleton, roots, angles, r, limb, lp.positions[off, limb.at(limb.end)] - miss[off], None, swivel, shifts
        )
    if misses is not None:
        if not settled:
            lp = leg_pose(skeleton, limb, roots[rows], angles[rows], _at(shifts, rows))
        misses[picked] = np.linalg.norm(lp.effector - contact, axis=-1)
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
    solved, ok, _ = reach_batch(skeleton, roots[rows], angles[rows], skeleton.names[limb.end], goals, swivel=swivel)
    ok = np.asarray(ok, bool)
    if not ok.any():
        return []
    rows, solved = rows[ok], np.array(solved)[ok]
    # the solver writes φ, ψ on the limit ranges' branch: put them back on the frame's own, so
    # the numbers run on without a whole turn between frames
    _same_branch(skeleton, limb, solved, angles[rows])
    if contact is not None:
        turn_end(skeleton, limb, roots[rows], solved, contact[ok])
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


def turn_end(skeleton, limb: Leg, roots, solved, contact, shifts=None) -> None:
    """The end joint's segment direction (in its limit frame) pointed at ``contact``, in place."""
    end = limb.end
    posed = leg_pose(skeleton, limb, roots, solved, shifts)
    wp = posed.rotations[:, limb.at(limb.middle)]  # the end joint's parent
    want = _unit(contact - posed.positions[:, limb.at(end)])
    local = np.einsum("ba,rcb,rc->ra", skeleton.limit_frames[end], wp, want)  # Lᵀ Wpᵀ d
    th, ph = np.degrees(polar_angles(local))
    if skeleton.free[end, 1]:
        state = solved[:, end]
        th, ph = nearest_swing(th, ph, state[:, 0], state[:, 1])
        solved[:, end, 0], solved[:, end, 1] = th, ph


__all__ = ["hold_limb", "reach_limb", "bend_poles"]
