"""No non-finite number is ever computed into a frame.

Interpolation sums and scales the keys' numbers: from a root at 1e308 a spline overflows to
infinity and the inbetweens read ``nan``. The keys are checked against the one limit on
coordinates and angles (``aohm.io.bounds``) before anything is computed, and the result after,
where a spline's overshoot could carry an inbetween past it; either is an InterpolationError
naming the key-frame (or the two around the inbetween), so a film the program would refuse to
open is never made.
"""

from __future__ import annotations

import numpy as np

from aohm.interp.timing import InterpolationError
from aohm.io.bounds import frame_problem
from aohm.model.film import Film


def check_keys(film: Film) -> None:
    at = np.flatnonzero(film.keys)
    shifts = film.shifts[at] if film.shifts is not None else None
    found = frame_problem(film.roots[at], film.angles[at], shifts)
    if found is not None:
        k, what = found
        raise InterpolationError(f"key-frame {int(at[k]) + 1}: {what}; interpolating from it would overflow")


def check_result(film: Film) -> None:
    found = frame_problem(film.roots, film.angles, film.shifts)
    if found is not None:
        f, what = found
        keys = np.flatnonzero(film.keys) + 1
        before = keys[keys <= f + 1]
        after = keys[keys > f + 1]
        gap = f"between key-frames {before[-1]} and {after[0]}" if len(before) and len(after) else "next to the keys"
        raise InterpolationError(
            f"the inbetweens {gap} overshoot: at frame {f + 1}, {what}; "
            f"bring the keys further inside the limit or interpolate linearly"
        )
