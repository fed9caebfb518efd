"""Key reduction: time and key-frames kept per real capture at 0.5, 1 and 2 cm.

Every capture in tests/data/bvh with more than a handful of frames is reduced with the
default inbetweener (spline, stage 2 on: the film's own, as `aohm reduce` does), as the file
gives its numbers and — where `--units auto` reads another unit (the walk is in inches) — in
centimetres, where the tolerance means what it says. Targets from the issue: a 1 000-frame
capture in ≤ 2 s; at 1 cm ≤ 15 % of the frames kept on the walking capture. The worst error is
measured again here from the written keys (inbetween + forward kinematics), not taken from the
reducer. Each reduction is timed ``REPEAT`` times after a warm-up one (the same keys each time:
the search is deterministic); the fastest run is the figure, the median and the spread beside it.
"""

from __future__ import annotations

import time

import numpy as np

from aohm.bench import Result
from aohm.bench.timing import Timing
from aohm.bench.bvh import BVH_DIR, NO_CAPTURES, WALK
from aohm.interp import inbetween
from aohm.interp.reduce import frame_errors, reduce_keys, world_points
from aohm.io.bvh import load_bvh
from aohm.io.units import UNITS, guess_unit, scaled_film

TOLERANCES = (0.5, 1.0, 2.0)
#: Captures with fewer frames than this are not worth reducing (the 2-frame Biovision example).
MIN_FRAMES = 10
#: Timed runs of each reduction (after the topic's one warm-up reduction).
REPEAT = 3


def timed_reduction(
    film, tol: float, repeat: int = REPEAT, clock=time.perf_counter, cpu_clock=time.process_time, **options
):
    """(the reduction, its wall Timing in seconds, the fastest run's CPU seconds) of ``repeat``
    runs of ``reduce_keys(film, tol, **options)``."""
    walls, cpus, r = [], [], None
    for _ in range(max(repeat, 1)):
        t0, c0 = clock(), cpu_clock()
        r = reduce_keys(film, tol, **options)
        walls.append(clock() - t0)
        cpus.append(cpu_clock() - c0)
    fastest = int(np.argmin(walls))
    return r, Timing(float(walls[fastest]), float(np.median(walls))), float(cpus[fastest])


def worst_error_cm(original, reduced) -> float:
    """Inbetween the reduced film's keys afresh and compare every joint and end with the original."""
    again, _ = inbetween(reduced, None)
    return float(frame_errors(world_points(original), again).max())


def _films():
    for path in sorted(BVH_DIR.glob("*.bvh")):
        film = load_bvh(path)
        if len(film) < MIN_FRAMES:
            continue
        yield path.name, "as in the file", film
        unit, _ = guess_unit(film.skeleton.height)
        if UNITS[unit] != 1.0:
            yield path.name, f"in cm ({unit} × {UNITS[unit]:g})", scaled_film(film, UNITS[unit])


def run() -> list[Result]:
    if not BVH_DIR.is_dir():
        return [Result("key reduction", None, "s", skipped=f"{BVH_DIR} not found ({NO_CAPTURES})")]
    results = []
    films = list(_films())
    if films:  # the warm-up: the first reduction fills the figure's tables and caches
        reduce_keys(films[0][2], TOLERANCES[-1])
    for name, how, film in films:
        n = len(film)
        for tol in TOLERANCES:
            r, timing, cpu = timed_reduction(film, tol)
            label = f"reduce {name} {how} ({n} frames) at {tol:g} cm"
            per_1000 = timing.min * 1000.0 / n
            # CPU time beside the wall time: on a shared machine the two part
            results.append(
                Result.timed(
                    f"{label}: time",
                    timing,
                    "s",
                    target="≤ 2 s" if n >= 1000 else None,
                    note=f"{per_1000:.2f} s per 1 000 frames, {cpu:.2f} s of CPU, "
                    f"{r.rounds} inbetweener passes, fastest of {REPEAT}",
                )
            )
            share = 100.0 * r.kept / n
            results.append(
                Result(
                    f"{label}: keys kept",
                    share,
                    "%",
                    target="≤ 15 %" if tol == 1.0 and name == WALK else None,
                    note=f"{r.kept} of {n} frames",
                )
            )
            results.append(
                Result(
                    f"{label}: worst error, measured again", worst_error_cm(film, r.film), "cm", target=f"≤ {tol:g} cm"
                )
            )
        if name == WALK and how != "as in the file":
            # what stage 2 (held contacts, the floor) costs in keys: the same capture without it
            r, timing, _ = timed_reduction(film, 1.0, repeat=1, stage2=False)
            results.append(
                Result(
                    f"reduce {name} {how} at 1 cm, keys for inbetweens without stage 2",
                    100.0 * r.kept / n,
                    "%",
                    note=f"{r.kept} of {n} frames in {timing.min:.2f} s",
                )
            )
            # and what the auto-clamped tangents cost: flat where a joint turns back among the keys
            r, timing, _ = timed_reduction(film, 1.0, repeat=1, clamp=False)
            results.append(
                Result(
                    f"reduce {name} {how} at 1 cm, keys for inbetweens with tangents not clamped",
                    100.0 * r.kept / n,
                    "%",
                    note=f"{r.kept} of {n} frames in {timing.min:.2f} s",
                )
            )
    return results
