"""One joint's edit at a key (a slider, a ring, a typed value): when stage 2 cannot see the
joints it changed, only their stage 1 and joint-limit correction are evaluated again
(``aohm.interp.live.settle``) — each joint's stage 1 is its own, so the frames come out as the
whole inbetweener makes them, at a fraction of its cost."""

from __future__ import annotations

import numpy as np

from aohm.interp.contacts import contacts, held
from aohm.interp.ease import eased
from aohm.interp.limits import bring_inside
from aohm.interp.pipeline import interpolate_states
from aohm.interp.splines import gap_overrides
from aohm.interp.timing import Timing, layout
from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.gaps import MODES


def stage_two_blind(film: Film, joints: np.ndarray, before: Film | None) -> bool:
    """Can stage 2 not see a change of ``joints`` at the one stale key? (``aohm.interp.live.settle``)"""
    if film.stale is None or len(film.stale) != 1 or film.shifts is not None or not len(joints):
        return False
    lo, hi, _ = film.stale[0]
    if hi != lo + 1 or before is None or len(before) != 1:
        return False
    others = np.ones(len(film.skeleton), bool)
    others[joints] = False
    if (before.keyed()[0] != film.keyed()[lo])[others].any():
        return False  # another joint gained or lost a key there: its curve changes too
    s = film.inbetweening
    if not s.stage2:
        return True
    sk = film.skeleton
    moved = set(joints.tolist())
    cands = contacts(sk)
    if any(moved & set(c.limb.chain) for c in cands if c.foot) or 0 in moved:
        return False
    hands = [c for c in cands if not c.foot and moved & set(c.limb.chain)]
    if not hands:
        return True
    kf = np.flatnonzero(film.keys)
    at = int(np.searchsorted(kf, lo))
    window = kf[max(at - 3, 0) : at + 4]  # every gap the edit's reach touches
    roots, angles = film.roots[window].copy(), film.angles[window].copy()
    for _ in range(2):  # the keys after the edit, then before it
        eff = forward(sk, roots, angles).effectors
        if held(eff, tuple(hands), s.contact).any():
            return False
        mine = np.flatnonzero(window == lo)
        roots[mine], angles[mine] = before.roots[0], before.angles[0]
    return True


def stage_one(part: Film, whole: Film, joints: np.ndarray) -> np.ndarray:
    """Angles (F, J, 3) of ``part`` (a run from a whole key to a whole key, no joint keyed on its
    own timing) whose ``joints`` columns are their stage 1 and joint-limit correction, with the
    settings ``whole`` keeps, as ``aohm.interp.live.span`` gives them; the other columns are the part's own.
    Each joint's stage 1 and its correction are its own, so only these joints are computed (a
    slider on an arm that stage 2 does not see: ``settle``)."""
    sk = part.skeleton
    idx = np.flatnonzero(part.keys)
    keys = part.take(idx)
    tcb, ease, modes = part.tcb[idx], part.ease[idx[:-1]], part.mode[idx[:-1]]
    tangent = part.tangent[idx]
    timing = layout(np.diff(idx) - 1, len(sk))
    u = eased(timing.u, ease[timing.gap, 0], ease[timing.gap, 1]) if ease.any() else timing.u
    timing = Timing(timing.counts, timing.gap, u, timing.key_frames)
    angles = part.angles.copy()
    known = np.ones(angles.shape[:2], bool)  # the other joints: not tested, not corrected
    several = len(np.unique(modes)) > 1
    for code in np.unique(modes):
        mine = np.zeros((timing.frames, len(joints)), bool)
        _, made = interpolate_states(
            keys,
            timing,
            MODES[int(code)],
            u,
            tcb[:, 0],
            tcb[:, 1],
            tcb[:, 2],
            whole.inbetweening.clamp,
            mine,
            joints,
            tangent=tangent,
        )
        pick = np.flatnonzero(modes[timing.gap] == code) if several else np.arange(timing.frames)
        angles[pick[:, None], joints] = made[pick]
        known[pick[:, None], joints] = mine[pick]
    _, stepped = gap_overrides(tangent, len(idx) - 1)
    if stepped is not None:  # a stepped key's gap holds stage 1: no limit correction there
        known[stepped[timing.gap]] = True
    inb = ~timing.is_key
    nearer = np.where(u < 0.5, timing.gap, timing.gap + 1)
    sub = angles[inb]
    bring_inside(sk, sub, keys.angles[nearer[inb]], known[inb])
    angles[inb] = sub
    return angles


__all__ = ["stage_two_blind", "stage_one"]
