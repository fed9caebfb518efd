"""Stage 2's order of work (the package's docstring says what each step does): the contacts
held at both keys of a gap found, the held limbs reached (``hold``), then the floor kept
(``floor``), and what it did reported."""

from __future__ import annotations

import numpy as np

from aohm.interp.contacts import contacts, held
from aohm.interp.legs import legs
from aohm.interp.stage_two.floor import keep_floor, lowest, smooth_lift
from aohm.interp.stage_two.hold import contact_targets, hold_contacts
from aohm.interp.stage_two.report import StageTwo, rule_of
from aohm.interp.stage_two.terms import ALREADY_THERE, UP, shifts_at as _at
from aohm.interp.timing import Timing
from aohm.kinematics.fk import forward
from aohm.model.skeleton import Skeleton
from aohm.policy import CONTACT_TOLERANCE


def plant(
    skeleton: Skeleton,
    timing: Timing,
    roots: np.ndarray,
    angles: np.ndarray,
    tolerance: float = CONTACT_TOLERANCE,
    inbetween: np.ndarray | None = None,
    lower_root: bool = True,
    floor: float | None = 0.0,
    shifts: np.ndarray | None = None,
    released: np.ndarray | None = None,
) -> StageTwo:
    """Apply stage 2 to the output arrays in place (roots (F, 3), angles (F, J, 3)).

    ``floor``: the floor height (cm), or None for no floor rule. ``shifts`` (F, J, 3): how the
    film's sliding joints (a capture's hips under a still root, ...) are moved in each frame;
    stage 2 reads them, it does not change them. ``released`` (G, C) bool: contacts not held in
    a gap whatever their distance (the animator released them, ``aohm.interp.pins``)."""
    g = len(timing.counts)
    kf = timing.key_frames
    key_posed = forward(skeleton, roots[kf], angles[kf], _at(shifts, kf))
    eff_keys = key_posed.effectors  # (K, E, 3)
    cands = contacts(skeleton)
    hold = held(eff_keys, cands, tolerance)  # (G, C)
    if released is not None:  # contacts the animator released in these gaps (aohm.model.pins)
        hold &= ~np.asarray(released, bool).reshape(hold.shape)
    n_held = hold.sum(axis=1)
    root_moved = np.linalg.norm(roots[kf[1:]] - roots[kf[:-1]], axis=-1) > 0
    inb = ~timing.is_key if inbetween is None else inbetween
    pair = legs(skeleton)
    key_low = (
        lowest(skeleton, pair, roots[kf], angles[kf], shifts=_at(shifts, kf))
        if pair is not None and floor is not None
        else None
    )
    grounded = (
        np.zeros(g, bool)
        if key_low is None
        else (np.abs(key_low[:-1] - floor) <= tolerance) & (np.abs(key_low[1:] - floor) <= tolerance)
    )
    result = StageTwo(
        [tuple(c.name for c, h in zip(cands, hold[i]) if h) for i in range(g)],
        [rule_of(int(n_held[i]), bool(grounded[i]), bool(root_moved[i])) for i in range(g)],
        np.zeros(g),
        root_lowered_cm=np.zeros(g),
    )
    target = contact_targets(eff_keys, cands, timing)  # (F, C, 3) on the key line

    # --- held contacts: each held limb by reach, the root lowered where the legs fall short ----
    def hold_rows(rows, lower: bool) -> None:
        hold_contacts(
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
            result,
            lower,
            shifts,
            tolerance,
        )

    rows = np.flatnonzero((n_held[timing.gap] > 0) & inb)
    hold_rows(rows, lower_root)

    if pair is not None and floor is not None:
        before = angles.copy()
        under = keep_floor(
            skeleton, timing, roots, angles, inb, pair, cands, hold, grounded, key_low, floor, result, shifts
        )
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
            hold_rows(rows, False)
            lifted = set(result.lifted_frames) | {int(f) for f in rows[rise > 0]}
            grounded_frames = list(result.grounded_frames)
            keep_floor(
                skeleton,
                timing,
                roots,
                angles,
                inb & np.isin(np.arange(timing.frames), rows),
                pair,
                cands,
                hold,
                grounded,
                key_low,
                floor,
                result,
                shifts,
            )
            result.lifted_frames = sorted(lifted | set(result.lifted_frames))
            result.grounded_frames = grounded_frames
    return result


__all__ = ["plant"]
