"""Live inbetweens: every frame that is not a key is evaluated from the keys and kept current.

A film (``aohm.model.film``) holds its keys, the settings of each gap and a cache of evaluated
frames. An edit of keys marks the frames it changed (``Film.stale``); :func:`settle` then
re-evaluates exactly the gaps whose curve those keys move, with the two-stage inbetweener of
sections 3.2.2 and 3.2.3 (``aohm.interp.pipeline.inbetween``), so that no state exists in which
a key and its inbetweens disagree.

What an edit reaches. Gap i runs from whole key i to key i+1 (gap −1 is the lead before the
first key, gap K−1 the tail after the last: both hold their key's pose). A key's spline tangent
(Kochanek–Bartels) is made of its two neighbours, so a changed key k moves the tangents at k−1,
k and k+1 and with them gaps k−2 … k+1; stage 2 and the joint-limit correction are gap-local.
Nothing beyond is recomputed. A gap is evaluated from the window of keys one further out on each
side, which gives the same tangents as the whole film.

Baked frames (films saved before keys were live) are kept as stored; the gaps on either side of
a key that is edited lose their baked frames and are evaluated from then on.

Joints keyed on their own timing (``Film.joint_keys``) follow their own keys: stage 1 of each
such joint runs through its own key sequence (the whole keys and its own), then the joint-limit
correction and stage 2 see every joint as it is.
"""

from __future__ import annotations

import numpy as np

from aohm.errors import FormatError
from aohm.interp.flight import ballistic, widen
from aohm.interp.one_joint import stage_one, stage_two_blind
from aohm.interp.own_keys import beyond_whole_keys, carry_joint_keys, own_timing
from aohm.interp.pipeline import inbetween
from aohm.model.film import Film
from aohm.model.gaps import MODES


def settle(film: Film, joints=None, before: Film | None = None) -> tuple[int, int] | None:
    """Evaluate what the film's stale frames reach, in place, and clear the marks; returns the
    0-based frames (start, stop) it may have written, or None when nothing was stale.

    With pins (``aohm.interp.pins``): the stale keys inside a pin's reach hold their pins first
    (the key is what the animator sees: a dragged pelvis leaves the pinned feet), then the
    inbetweens are evaluated and the pins held over the frames written.

    ``joints``: the joints a pose edit of one key changed, with ``before`` that key's frame as
    it was (a one-frame film). When no other joint's keys changed there and stage 2 cannot see
    them — no joint on a leg's chain (the
    root included), no hand whose chain they move held at either keys of a gap, before or after
    the edit — stage 2's result is the cache's, and only those joints' stage 1 is evaluated
    again: the same frames, without stage 2's cost (a slider on an arm)."""
    if film.stale is None:
        return None
    if film.pins:
        from aohm.interp import pins

        return pins.settle(film, joints, before, _settle, reach)
    return _settle(film, joints, before)


def _settle(film: Film, joints=None, before: Film | None = None) -> tuple[int, int] | None:
    """:func:`settle` without the pins."""
    if film.layers:  # the keys beneath the layers settle, then the layers go over them
        from aohm.interp import layers

        return layers.settle(film, _settle)
    only = None
    # flight: the root follows the centre of mass, which every joint moves
    if (
        joints is not None
        and not film.flight.any()
        and stage_two_blind(film, np.asarray(joints, int).reshape(-1), before)
    ):
        only = np.asarray(joints, int).reshape(-1)
    runs = _gap_ranges(film)
    film.stale = None
    written = []
    for first, last in runs:
        got = evaluate_gaps(film, first, last, only)
        if got is not None:
            written.append(got)
    if not written:
        return None
    return min(a for a, _ in written), max(b for _, b in written)


def _gap_ranges(film: Film) -> list[tuple[int, int]]:
    """The gap ranges (first, last) the stale runs reach, merged, after clearing the baked
    frames of the gaps that have a changed key as an end (or hold a run with no key)."""
    kf = np.flatnonzero(film.keys)
    k, n = len(kf), len(film)
    if k == 0:
        return []
    ranges: list[tuple[int, int]] = []
    for lo, hi, unbake in sorted(film.stale or ()):
        p = int(np.searchsorted(kf, lo))  # keys before the run
        q = int(np.searchsorted(kf, hi))  # keys before its end: keys p..q-1 are in it
        for g in range(max(p - 1, -1), min(max(q - 1, p - 1), k - 1) + 1) if unbake else ():
            a, b = _gap_span(kf, g, n)
            film.baked[a:b] = False
        first, last = max(p - 2, -1), min(q, k - 1)
        if film.flight.any():  # a flight's keys reach all of it (aohm.interp.flight)
            first, last = widen(film, first, last)
        if ranges and first <= ranges[-1][1] + 1:
            ranges[-1] = (ranges[-1][0], max(ranges[-1][1], last))
        else:
            ranges.append((first, last))
    return ranges


def evaluate(film: Film) -> Film:
    """Evaluate every frame of the film that is neither a key nor baked, in place; returns it.
    Pins hold over the frames evaluated (the keys hold theirs since their edit)."""
    _evaluate(film)
    if film.pins:
        from aohm.interp import pins

        pins.hold(film)
    return film


def _evaluate(film: Film) -> Film:
    """:func:`evaluate` without the pins."""
    if film.layers:
        from aohm.interp import layers

        return layers.evaluate(film, _evaluate)
    film.stale = None
    k = int(np.count_nonzero(film.keys))
    if k:
        evaluate_gaps(film, -1, k - 1)
    return film


def evaluated(film: Film) -> Film:
    """A copy of the film with its frames evaluated afresh from its keys (the film's own cache
    is not read): what :func:`settle` keeps the film equal to."""
    return evaluate(film.copy())


def _gap_span(kf: np.ndarray, g: int, n: int) -> tuple[int, int]:
    """0-based frames strictly inside gap ``g`` (−1: the lead, K−1: the tail)."""
    if g < 0:
        return 0, int(kf[0])
    if g >= len(kf) - 1:
        return int(kf[-1]) + 1, n
    return int(kf[g]) + 1, int(kf[g + 1])


def evaluate_gaps(film: Film, first: int, last: int, joints=None) -> tuple[int, int] | None:
    """Evaluate gaps ``first``..``last`` (−1 … K−1) of the film in place: every frame in them
    that is not a whole key and not baked; a joint's own keys keep their values. ``joints``:
    only these joints' states, by stage 1 (``settle`` knows stage 2 does not see them)."""
    kf = np.flatnonzero(film.keys)
    k, n = len(kf), len(film)
    if k == 0 or first > last:
        return None
    written = []
    for g, key in ((-1, 0), (k - 1, k - 1)):  # the lead and the tail hold their key
        if first <= g <= last:
            a, b = _gap_span(kf, g, n)
            if b > a:
                _hold(film, np.arange(a, b), int(kf[key]), joints)
                beyond_whole_keys(film, np.arange(a, b), int(kf[key]), joints)
                written.append((a, b))
    i0, i1 = max(first, 0), min(last, k - 2)
    if i0 <= i1:
        w0, w1 = max(i0 - 1, 0), min(i1 + 2, k - 1)
        a0, b0 = int(kf[w0]), int(kf[w1])
        part = film.take(slice(a0, b0 + 1))
        lo, hi = int(kf[i0]) + 1, int(kf[i1 + 1])
        rows = np.arange(lo, hi)
        if joints is not None and not part.joint_keys.any():
            angles = stage_one(part, film, np.asarray(joints, int))
            _write(film, rows, None, angles[rows - a0], None, joints)
        else:
            wanted = np.zeros(w1 - w0, bool)
            wanted[i0 - w0 : i1 - w0 + 1] = True
            more = {}
            if film.pins and any(p.release for p in film.pins):  # contacts the animator released
                from aohm.interp.pins import released

                more["released"] = released(film, kf[w0 : w1 + 1])
            roots, angles, shifts = span(part, film, stage2=joints is None, wanted=wanted, **more)
            if joints is None and film.flight.any():  # the gaps in the air follow gravity
                ballistic(film, a0, roots, angles, shifts)
            _write(
                film, rows, roots[rows - a0], angles[rows - a0], None if shifts is None else shifts[rows - a0], joints
            )
        written.append((lo, hi))
    if not written:
        return None
    return min(a for a, _ in written), max(b for _, b in written)


def _hold(film: Film, rows: np.ndarray, key: int, joints=None) -> None:
    """Frames ``rows`` hold the pose of frame ``key`` (before the first key, after the last)."""
    m = len(rows)
    _write(
        film,
        rows,
        np.repeat(film.roots[key][None], m, 0),
        np.repeat(film.angles[key][None], m, 0),
        None if film.shifts is None else np.repeat(film.shifts[key][None], m, 0),
        joints,
    )


def _write(film: Film, rows, roots, angles, shifts, joints=None) -> None:
    """Put evaluated states into the film's cache: not over whole keys, baked frames or the
    values of a joint's own keys; ``joints``: only those joints' states (never the root's)."""
    free = ~film.keys[rows] & ~film.baked[rows]
    rows, angles = rows[free], angles[free]
    roots = None if roots is None else roots[free]
    if not len(rows):
        return
    if joints is not None:
        own = film.joint_keys[rows][:, joints]
        film.angles[rows[:, None], joints] = np.where(
            own[:, :, None], film.angles[rows[:, None], joints], angles[:, joints]
        )
        return
    own = film.joint_keys[rows]  # (R, J)
    if own.any():
        angles = np.where(own[:, :, None], film.angles[rows], angles)
        roots = np.where(own[:, :1], film.roots[rows], roots)
    film.angles[rows] = angles
    film.roots[rows] = roots
    if shifts is not None and film.shifts is not None:
        shifts = shifts[free]
        if own.any():
            shifts = np.where(own[:, :, None], film.shifts[rows], shifts)
        film.shifts[rows] = shifts


def span(part: Film, whole: Film, stage2: bool = True, wanted=None, released=None):
    """Evaluated (roots, angles, shifts) of every frame of ``part``, a run of a film from a whole
    key to a whole key, with the settings ``whole`` keeps (its per-gap modes, per-key tension,
    continuity and bias, per-gap ease and the film's stage 2 settings; ``stage2`` False: stage 1
    only, whatever the film says; ``wanted``: (G,) bool, the gaps whose frames are needed, as
    ``inbetween`` takes it; ``released``: (G, C) bool, contacts stage 2 does not hold,
    ``aohm.interp.pins.released``)."""
    idx = np.flatnonzero(part.keys)
    keys = part.take(idx)
    keys.flight[:] = False  # a flight is made of the whole film's keys: evaluate_gaps flies it
    counts = np.diff(idx) - 1
    tcb = part.tcb[idx]
    ease = part.ease[idx[:-1]]
    modes = part.mode[idx[:-1]]
    tangent = part.tangent[idx]
    s = whole.inbetweening
    roots = angles = shifts = None
    own = own_timing(part) if part.joint_keys.any() else None
    for code in np.unique(modes):
        mode = MODES[int(code)]
        hook = None if own is None else (lambda timing, r, a, sh, known, mode=mode: own(mode, r, a, sh, known))
        made, _ = inbetween(
            keys,
            counts,
            mode,
            tension=tcb[:, 0],
            continuity=tcb[:, 1],
            bias=tcb[:, 2],
            ease=ease if ease.any() else None,
            stage2=s.stage2 and stage2,
            plant_tolerance=s.contact,
            floor=s.floor,
            clamp=s.clamp,
            joints_of_their_own=hook,
            wanted=wanted,
            tangent=tangent,
            released=released,
        )
        if roots is None:
            roots, angles, shifts = made.roots, made.angles, made.shifts
            if len(np.unique(modes)) == 1:
                break
            roots, angles = roots.copy(), angles.copy()
            shifts = None if shifts is None else shifts.copy()
        else:
            gap = np.repeat(np.arange(len(counts)), counts + 1)
            pick = np.flatnonzero(modes[gap] == code)
            assert angles is not None  # set with the roots, by the first mode
            roots[pick], angles[pick] = made.roots[pick], made.angles[pick]
            if shifts is not None and made.shifts is not None:
                shifts[pick] = made.shifts[pick]
    return roots, angles, shifts


def reach(film: Film) -> tuple[int, int] | None:
    """The 0-based frames (start, stop) that :func:`settle` may change for the film's stale
    marks, the marked frames included: what a pose edit's undo step keeps to put them back."""
    if film.stale is None:
        return None
    lo = min(run[0] for run in film.stale)
    hi = max(run[1] for run in film.stale)
    kf = np.flatnonzero(film.keys)
    k, n = len(kf), len(film)
    if k == 0:
        return lo, hi
    p, q = int(np.searchsorted(kf, lo)), int(np.searchsorted(kf, hi))
    first, last = widen(film, max(p - 2, -1), min(q, k - 1))
    a = _gap_span(kf, first, n)[0]
    b = _gap_span(kf, last, n)[1]
    return min(a, lo), max(b, hi)


#: Stored inbetweens further than this from their keys' evaluation (degrees, cm) contradict them.
AGREE = 1e-6


def disagreement(film: Film) -> tuple[int, str, float] | None:
    """The first evaluated inbetween (not a key, not baked) that differs from what the film's
    keys and settings give: (0-based frame, what differs, by how much), or None."""
    fresh = evaluated(film)
    free = ~film.keys & ~film.baked
    if not free.any():
        return None
    da = np.abs(fresh.angles - film.angles).max(axis=2)  # (F, J)
    dr = np.abs(fresh.roots - film.roots).max(axis=1)
    worst = np.maximum(da.max(axis=1), dr)
    if film.shifts is not None and fresh.shifts is not None:
        worst = np.maximum(worst, np.abs(fresh.shifts - film.shifts).max(axis=(1, 2)))
    bad = np.flatnonzero(free & ~(worst <= AGREE))
    if not len(bad):
        return None
    i = int(bad[0])
    if dr[i] >= da[i].max():
        return i, "the root", float(dr[i])
    j = int(np.argmax(da[i]))
    return i, film.skeleton.names[j], float(da[i, j])


def check_agrees(film: Film) -> None:
    """FormatError on the frame's line when a film read from a file has evaluated inbetweens
    (I lines) that its keys do not give (a film edited by hand, or by another program)."""
    source = getattr(film, "source", None)
    if source is None or not (~film.keys & ~film.baked).any():
        return
    bad = disagreement(film)
    if bad is not None:
        i, what, by = bad
        path, lines = source
        raise FormatError(
            path,
            int(lines[i]) if lines is not None else None,
            f"frame {i + 1} is an evaluated inbetween (I) but its keys give another pose "
            f"({what} differs by {by:.6g}); mark it B (baked) to keep it, or edit the keys",
        )


def interpolate(film: Film, inbetweens=None, mode: str | None = None, **settings):
    """:func:`_interpolate`, the pins' ranges following the keys as they are respaced (a frame
    a third of the way through its gap stays a third of the way through) and held again."""
    made, report = _interpolate(film, inbetweens, mode, **settings)
    if film.pins or film.layers:
        from aohm.interp.pins import carry

        made = carry(film, made)
    return made, report


def _interpolate(film: Film, inbetweens=None, mode: str | None = None, **settings):
    """INTER-POL on a whole film: ``inbetweens`` (one number, one per gap, or None for the
    present spacing) frames between its keys, in ``mode`` for every gap (None: each gap keeps
    its own), with the film's own per-key and per-gap settings; ``settings`` (stage2, contact,
    floor, clamp) change the film's inbetweening first. Returns (film, report): a new film whose
    every inbetween is evaluated (none baked), and what stage 2 did.

    A film whose gaps all share one mode goes through the inbetweener in one call, which also
    gives the report; otherwise the keys are laid out at the new spacing and evaluated."""
    from dataclasses import replace

    if film.layers:  # the keys beneath the layers are inbetweened; the layers stay on top
        from aohm.interp import layers

        return layers.beneath(film, lambda f: _interpolate(f, inbetweens, mode, **settings))
    idx = np.flatnonzero(film.keys)
    keys = film.take(idx)
    s = replace(film.inbetweening, **settings) if settings else film.inbetweening
    modes = keys.mode[:-1] if mode is None else np.full(len(idx) - 1, MODES.index(mode), np.int8)
    tcb, ease, tangent = keys.tcb, keys.ease[:-1], keys.tangent
    one = MODES[int(modes[0])] if len(modes) and (modes == modes[0]).all() else None
    if one is not None and not film.joint_keys.any():
        made, report = inbetween(
            film,
            inbetweens,
            one,
            tension=tcb[:, 0],
            continuity=tcb[:, 1],
            bias=tcb[:, 2],
            ease=ease if ease.any() else None,
            stage2=s.stage2,
            plant_tolerance=s.contact,
            floor=s.floor,
            clamp=s.clamp,
            tangent=tangent,
        )
        return made, report
    # several modes, or joints keyed on their own timing: lay the keys out and evaluate
    from aohm.interp.timing import current_counts, gap_counts

    counts = gap_counts(current_counts(film.keys) if inbetweens is None else inbetweens, len(idx))
    made, report = inbetween(
        keys,
        counts,
        MODES[int(modes[0])] if len(modes) else "spline",
        stage2=s.stage2,
        plant_tolerance=s.contact,
        floor=s.floor,
        clamp=s.clamp,
    )
    out = film.joined(film.take(slice(0, idx[0])), made, film.take(slice(idx[-1] + 1, None)))
    out.inbetweening = s
    at = np.flatnonzero(out.keys)
    out.mode[at[:-1]] = modes
    out.flight[at] = keys.flight
    out.tcb[at], out.ease[at[:-1]], out.tangent[at] = tcb, ease, tangent
    out.baked[at[0] : at[-1] + 1] = False
    carry_joint_keys(film, idx, out, at)
    return evaluate(out), report


def bake(film: Film) -> Film:
    """A copy of the film with every frame a whole key holding the pose it shows (evaluated
    first): dense frames for other tools; nothing is evaluated any more."""
    out = film.copy()
    settle(out)
    if out.layers:  # the layers become part of the frames
        from aohm.interp.layers import flatten

        flatten(out)
    out.keys[:] = True
    out.joint_keys[:] = False
    out.flight[:] = False  # every frame a key: no gap is left to fly
    out.baked[:] = False
    out.stale = None
    return out
