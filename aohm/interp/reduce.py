"""Key reduction: the fewest key-frames from which the film's own inbetweener gives the film back.

A capture imports with every frame a key. ``reduce_keys`` chooses a subset of its frames as
key-frames such that ``aohm.interp.inbetween`` (the mode and stage 2 settings given: by default
the editor's own) reproduces every frame within a tolerance, measured as the distance between
world positions of every joint and end-effector (``aohm.kinematics.fk.forward``). The unkept
frames become the inbetweens the inbetweener computes, so the film that comes out is exactly the
film the editor would make from those keys.

The search works on whole films, one inbetweener pass per round (the inbetweener is vectorised
over frames; a per-gap Python search would call it thousands of times):

1. plan: the fewest keys under a cheap stand-in for the inbetweener, by dynamic programming
   (``aohm.interp.reduce_plan``); the inbetweener measures the plan, and where it misses a point
   by more than the tolerance, that point's allowance in the stand-in is tightened over the gap
   (by the ratio it missed by) and the plan made again, until the inbetweener keeps every frame
   (the walk in cm at 1 cm: 158 keys in the end, where the top-down split from seeds kept 182
   with the same inbetweener);
2. split, only if the plans did not settle: each gap whose worst frame is off by more than the
   tolerance gets that frame as a new key (Douglas–Peucker's split, all gaps at once);
3. prune: every third interior key is taken out at once; the gaps that then go over the
   tolerance — and their neighbours, since the C1 spline's tangents reach one key further —
   get their keys back, round by round, until none is over. Three phases cover every key; the
   pass repeats while it removes something.

The result is checked as the search goes: the last evaluation is of the keys returned, so the
worst error reported is the one the film has.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.errors import AohmError
from aohm.interp import DEFAULT_MODE, MODES, inbetween
from aohm.interp.reduce_plan import StandIn
from aohm.kinematics.fk import forward_film
from aohm.model.film import Film


class ReductionError(AohmError):
    """A tolerance or mode the reducer cannot work with."""


@dataclass
class Reduction:
    """The reduced film (keys chosen, inbetweens recomputed) and how well it matches.

    error_cm: per frame, the largest distance of a joint or end-effector from the original;
    worst_cm / worst_frame (1-based): the largest of those; rounds: inbetweener passes used."""

    film: Film
    error_cm: np.ndarray
    rounds: int
    tolerance: float
    mode: str

    @property
    def kept(self) -> int:
        return int(np.count_nonzero(self.film.keys))

    @property
    def worst_cm(self) -> float:
        return float(self.error_cm.max(initial=0.0))

    @property
    def worst_frame(self) -> int:
        return int(np.argmax(self.error_cm)) + 1 if len(self.error_cm) else 0

    def as_dict(self) -> dict:
        n = len(self.film)
        return {
            "frames": n,
            "keys": self.kept,
            "kept_fraction": self.kept / n if n else 0.0,
            "worst_cm": self.worst_cm,
            "worst_frame": self.worst_frame,
            "tolerance_cm": self.tolerance,
            "mode": self.mode,
            "rounds": self.rounds,
        }


def world_points(film: Film) -> np.ndarray:
    """(F, J + E, 3): every joint and end-effector of every frame, in cm."""
    posed = forward_film(film)
    return np.concatenate([posed.positions, posed.effectors], axis=1)


def point_errors(reference: np.ndarray, film: Film) -> np.ndarray:
    """(F, J + E): the distance (cm) of each of ``film``'s points from ``reference``."""
    d = world_points(film) - reference
    return np.sqrt(np.einsum("fjk,fjk->fj", d, d))


def frame_errors(reference: np.ndarray, film: Film) -> np.ndarray:
    """Per frame, the largest distance (cm) between ``film``'s points and ``reference``."""
    return point_errors(reference, film).max(axis=1)


def check_tolerance(tolerance) -> float:
    try:
        t = float(tolerance)
    except (TypeError, ValueError):
        raise ReductionError(f"tolerance must be a number of cm, not {tolerance!r}") from None
    if not (np.isfinite(t) and t > 0):
        raise ReductionError(f"tolerance must be a finite number of cm above 0, not {tolerance}")
    return t


class _Evaluator:
    """The inbetweener on a key set, and the per-frame error against the original film (and
    each point's, kept in ``points``)."""

    def __init__(self, film: Film, mode: str, options: dict):
        self.film = film
        self.mode = mode
        self.options = options
        self.reference = world_points(film)
        self.rounds = 0
        self.points: np.ndarray | None = None  # (F, J + E) errors of the last call's points

    def __call__(self, keys: np.ndarray) -> tuple[Film, np.ndarray]:
        trial = self.film.take(slice(None), keys=keys)
        out, _ = inbetween(trial, None, self.mode, **self.options)
        self.rounds += 1
        points = self.points = point_errors(self.reference, out)
        return out, points.max(axis=1)


def _gap_of(keys: np.ndarray) -> np.ndarray:
    """Per frame, the index of the gap it lies in (the key at its start is gap i's first frame)."""
    return np.cumsum(keys) - 1


def _gap_worst(keys: np.ndarray, err: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per gap between consecutive keys: (worst error, frame index of it)."""
    starts = np.flatnonzero(keys)
    worst = np.maximum.reduceat(err, starts)
    gap = _gap_of(keys)
    # first frame of each gap with its worst error: sort by gap, then by error descending
    order = np.lexsort((-err, gap))
    first = np.r_[0, np.flatnonzero(np.diff(gap[order])) + 1]
    return worst, order[first]


def _planned(evaluate: _Evaluator, tol: float, calibrations: int):
    """Keys from the stand-in's plans, its allowances tightened where the inbetweener missed:
    (keys, out, err, settled)."""
    stand_in = StandIn(evaluate.reference, PLAN_START * tol)
    allowance = np.full(evaluate.reference.shape[:2], PLAN_START * tol)
    missed: set[tuple[int, int]] = set()
    for _ in range(max(calibrations, 1)):
        keys = stand_in.plan(allowance)
        out, err = evaluate(keys)
        starts = np.flatnonzero(keys)
        assert evaluate.points is not None  # the call above measured them
        worst = np.maximum.reduceat(evaluate.points, starts, axis=0)  # (K, P) per gap
        over = worst > tol
        if not over.any():
            return keys, out, err, True
        # each point missed: its allowance over the whole gap by the ratio the inbetweener
        # missed by (PLAN_TIGHTEN at least); a gap planned again after missing, under what the
        # stand-in itself misses there, so it does not come back a third time
        factor = np.where(over, np.minimum(PLAN_TIGHTEN, tol / np.maximum(worst, 1e-300)), 1.0)
        ends = np.append(starts[1:], starts[-1])
        failed = {(int(starts[i]), int(ends[i])) for i in np.flatnonzero(over.any(axis=1))}
        again = np.flatnonzero([(a, b) in missed for a, b in zip(starts.tolist(), ends.tolist())])
        missed = failed
        cap = np.full(worst.shape, np.inf)
        if len(again):
            cap[again] = np.where(over[again], stand_in.misses(starts[again], ends[again]), np.inf)
        gap = _gap_of(keys)
        allowance = np.minimum(allowance, cap[gap]) * factor[gap]
    return keys, out, err, False


def _split(evaluate: _Evaluator, keys: np.ndarray, tol: float, out=None, err=None):
    if out is None:
        out, err = evaluate(keys)
    while True:
        worst, at = _gap_worst(keys, err)
        over = worst > tol
        if not over.any():
            return keys, out, err
        keys = keys.copy()
        keys[at[over]] = True
        out, err = evaluate(keys)


def _prune(evaluate: _Evaluator, keys: np.ndarray, out: Film, err: np.ndarray, tol: float, passes: int = 3):
    changed = True
    while changed and passes > 0:
        changed = False
        passes -= 1
        for phase in range(3):
            interior = np.flatnonzero(keys)[1:-1]
            removed = interior[phase::3]
            if not len(removed):
                continue
            trial = keys.copy()
            trial[removed] = False
            t_out, t_err = evaluate(trial)
            while True:
                worst, _ = _gap_worst(trial, t_err)
                bad = np.flatnonzero(worst > tol)
                if not len(bad):
                    break
                # the failing gaps and one gap either side (the spline's tangents at a key
                # use its neighbours) get back the keys this phase took out of them
                n_gaps = len(worst)
                near = np.unique(np.clip(np.concatenate([bad - 1, bad, bad + 1]), 0, n_gaps - 1))
                gap = _gap_of(trial)[removed]
                back = removed[np.isin(gap, near)]
                if not len(back):  # the failure is not near this phase's removals: undo them all
                    back = removed
                trial[back] = True
                removed = removed[~np.isin(removed, back)]
                if not len(removed):
                    break
                t_out, t_err = evaluate(trial)
            if len(removed):
                keys, out, err = trial, t_out, t_err
                changed = True
    return keys, out, err


#: The stand-in's allowance to start from, as a fraction of the tolerance (also the loosest it
#: gets), and the most of it kept where the inbetweener missed, per plan. Chosen on the shared
#: captures as the fewest keys in total over all twelve reductions of `aohm bench reduce`
#: (start 1.0 / 1.05 / 1.1 / 1.15 with 0.95: 1181 / 1182 / 1160 / 1174 keys; 1.1 with 0.9:
#: 1174). The walk in cm at 1 cm alone moves by ±5 keys with the start (163 / 162 / 158 / 163).
#: Loosening again where a plan had room saved 1 key for 6 more passes, so it does not.
PLAN_START = 1.1
PLAN_TIGHTEN = 0.95
#: Plans made at most before the split takes over (they settle in 7–12 on the captures).
PLAN_CALIBRATIONS = 16
#: Prune passes at most: passes repeat while they take a key out (a long still stretch empties
#: by thirds), usually two or three.
PRUNE_PASSES = 8


def reduce_keys(
    film: Film,
    tolerance,
    mode: str = DEFAULT_MODE,
    *,
    prune: int = PRUNE_PASSES,
    calibrations: int = PLAN_CALIBRATIONS,
    **options,
) -> Reduction:
    """The film with as few key-frames as the search finds such that ``inbetween`` (``mode``
    and ``options``, e.g. ``stage2=False``) puts every joint and end-effector of every frame
    within ``tolerance`` cm of where ``film`` has it. Every frame of ``film`` counts as the
    truth, key or not; the first and last frames are always keys. ``film`` is not changed."""
    tol = check_tolerance(tolerance)
    if mode not in MODES:
        raise ReductionError(f"unknown interpolation mode {mode!r}; expected one of {', '.join(MODES)}")
    n = len(film)
    if n == 0:
        raise ReductionError("the film has no frames to reduce")
    if n <= 2:
        keys = np.ones(n, bool)
        return Reduction(film.take(slice(None), keys=keys), np.zeros(n), 0, tol, mode)
    evaluate = _Evaluator(film, mode, options)
    keys, out, err, settled = _planned(evaluate, tol, calibrations)
    if not settled:
        keys, out, err = _split(evaluate, keys, tol, out, err)
    if prune:
        keys, out, err = _prune(evaluate, keys, out, err, tol, prune)
    return Reduction(out, err, evaluate.rounds, tol, mode)
