"""Joints keyed on their own timing (``Film.joint_keys``): a joint's own keys between the whole
keys, its stage 1 through them; before the first whole key and after the last; and its keys
carried along when their gap is retimed."""

from __future__ import annotations

import numpy as np

from aohm.interp.limits import bring_inside
from aohm.interp.pipeline import interpolate_shifts, interpolate_states
from aohm.interp.timing import layout
from aohm.model.film import Film
from aohm.model.gaps import MODES


def own_timing(part: Film):
    """The stage 1 of joints keyed on their own timing in ``part``: each group of joints with the
    same keys is interpolated through its own key frames (its values at the whole keys and at its
    own keys), with the film's tension, continuity and bias at those keys."""
    keyed = part.keyed()
    groups: dict[bytes, list[int]] = {}
    for j in np.flatnonzero(part.joint_keys.any(axis=0)):
        groups.setdefault(keyed[:, j].tobytes(), []).append(int(j))

    def apply(mode, roots, angles, shifts, known):
        sk = part.skeleton
        for pattern, joints in groups.items():
            at = np.flatnonzero(np.frombuffer(pattern, bool))
            own = part.take(at, keys=True)
            timing = layout(np.diff(at) - 1, len(sk))
            t, c, b = (part.tcb[at, i] for i in range(3))
            r, a = interpolate_states(
                own, timing, mode, timing.u, t, c, b, part.inbetweening.clamp, tangent=part.tangent[at]
            )
            cols = np.array(joints)
            angles[:, cols] = a[:, cols]
            known[:, cols] = False
            if 0 in joints:  # the root's translation goes with the root joint
                roots[:] = r
            if shifts is not None:
                sh = interpolate_shifts(own, timing, mode, timing.u, t, c, b, part.inbetweening.clamp, part.tangent[at])
                if sh is not None:  # a film with shifts has them at its keys too
                    shifts[:, cols] = sh[:, cols]

    return apply


def beyond_whole_keys(film: Film, rows: np.ndarray, key: int, joints=None) -> None:
    """Before the first whole key (``rows`` ending at ``key``) or after the last (starting after
    it), a joint keyed on its own timing there goes from its own keys to the whole key and on,
    in the mode and with the settings of the key beside them, limits kept; beyond its outermost
    own key it holds that key's value (held frames jumping to an own key and back would pop).
    ``joints``: only these joints (``aohm.interp.live.settle``'s one-joint path)."""
    own = film.joint_keys[rows]
    cols = np.flatnonzero(own.any(axis=0))
    if joints is not None:
        cols = np.intersect1d(cols, np.asarray(joints, int))
    if not len(cols):
        return
    sk = film.skeleton
    lead = rows[-1] < key
    for c in cols.tolist():
        mine = rows[own[:, c]]
        at = np.r_[mine, key] if lead else np.r_[key, mine]
        part = film.take(at, keys=True)
        timing = layout(np.diff(at) - 1, len(sk))
        t, cc, b = (film.tcb[at, i] for i in range(3))
        known = np.zeros((timing.frames, 1), bool)
        r, a = interpolate_states(
            part,
            timing,
            MODES[int(film.mode[key])],
            timing.u,
            t,
            cc,
            b,
            film.inbetweening.clamp,
            known,
            np.array([c]),
            tangent=film.tangent[at],
        )
        span_rows = np.arange(at[0], at[-1] + 1)
        sub = film.angles[span_rows].copy()
        sub[:, c] = a[:, 0]
        inside = np.ones(sub.shape[:2], bool)
        inside[:, c] = known[:, 0] | timing.is_key
        nearer = np.where(timing.u < 0.5, timing.gap, timing.gap + 1)
        bring_inside(sk, sub, part.angles[nearer], inside)
        free = ~film.keys[span_rows] & ~film.baked[span_rows] & ~film.joint_keys[span_rows, c]
        film.angles[span_rows[free], c] = sub[free, c]
        if c == 0:
            film.roots[span_rows[free]] = r[free]
        hold = rows[(rows < at[0]) if lead else (rows > at[-1])]
        hold = hold[~film.baked[hold]]
        end = int(at[0] if lead else at[-1])
        film.angles[hold, c] = film.angles[end, c]
        if c == 0:
            film.roots[hold] = film.roots[end]


def carry_joint_keys(film: Film, old_keys: np.ndarray, out: Film, new_keys: np.ndarray) -> None:
    """A joint's own keys keep their place in their gap when the gap is retimed: a key a third
    of the way through stays a third of the way through (rounded; a gap left without
    inbetweens has no room for it). ``old_keys`` (0-based frames of ``film``, ascending) become
    ``new_keys`` in ``out``; the joint keys between them are written into ``out``."""
    frames, joints = np.nonzero(film.joint_keys[old_keys[0] : old_keys[-1] + 1])
    frames = frames + old_keys[0]
    if not len(frames):
        return
    g = np.searchsorted(old_keys, frames, side="right") - 1
    a0, a1, b0, b1 = old_keys[g], old_keys[g + 1], new_keys[g], new_keys[g + 1]
    to = b0 + np.rint((frames - a0) * (b1 - b0) / (a1 - a0)).astype(int)
    ok = (to > b0) & (to < b1)
    frames, joints, to = frames[ok], joints[ok], to[ok]
    out.angles[to, joints] = film.angles[frames, joints]
    root = joints == 0
    out.roots[to[root]] = film.roots[frames[root]]
    if out.shifts is not None and film.shifts is not None:
        out.shifts[to, joints] = film.shifts[frames, joints]
    out.joint_keys[to, joints] = True


__all__ = ["own_timing", "beyond_whole_keys", "carry_joint_keys"]
