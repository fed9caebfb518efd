"""Units of a capture: scaling a film to centimetres, and guessing the unit from its height.

The program works in centimetres (docs/design.md section 3); BVH has no unit field, and captures
come in cm, metres or inches. ``auto`` reads the figure's height (joints and end sites of the
initial orientation) and picks the unit that makes it a plausible human height — a standing
person is 100–220 cm, children and crouched rest poses down to ~50 cm — and says which it
picked, so a wrong guess is visible and can be overridden with an explicit unit or scale.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from aohm.errors import AohmError
from aohm.policy import MAX_COORDINATE
from aohm.model.film import Film
from aohm.model.skeleton import SegmentShape, Skeleton

#: Centimetres per unit.
UNITS = {"cm": 1.0, "m": 100.0, "in": 2.54}
UNIT_WORDS = {"cm": "centimetres", "m": "metres", "in": "inches"}
#: Heights (cm) a captured human figure plausibly has once in the right unit.
PLAUSIBLE_CM = (100.0, 230.0)


class ScaleError(AohmError):
    """A scale or unit that cannot be used."""


def check_scale(scale) -> float:
    try:
        s = float(scale)
    except (TypeError, ValueError):
        raise ScaleError(f"scale must be a number, not {scale!r}") from None
    if not (math.isfinite(s) and s > 0):
        raise ScaleError(f"scale must be a finite number above 0, not {scale}")
    return s


def guess_unit(height: float) -> tuple[str, str]:
    """(unit, why) for a figure ``height`` units tall: the unit whose height in cm is
    plausible, the one nearest a 170 cm person when several are (or none is)."""
    if not (math.isfinite(height) and height > 0):
        return "cm", "the figure has no height; taken as centimetres"
    lo, hi = PLAUSIBLE_CM
    fits = [u for u, f in UNITS.items() if lo <= height * f <= hi]
    pool = fits or list(UNITS)
    unit = min(pool, key=lambda u: abs(math.log(height * UNITS[u] / 170.0)))
    cm = height * UNITS[unit]
    why = f"height {height:.4g} units reads as {cm:.4g} cm in {UNIT_WORDS[unit]}" + (
        "" if fits else " (no unit gives a usual human height; nearest taken)"
    )
    return unit, why


def resolve_scale(film: Film, scale=None, units: str | None = None) -> tuple[float, str | None]:
    """(cm per unit, what was decided in words or None) from ``--scale`` and ``--units``."""
    if scale is not None and units is not None:
        raise ScaleError("give either a scale or units, not both")
    if scale is not None:
        s = check_scale(scale)
        return s, (f"scaled by {s:g}" if s != 1.0 else None)
    if units is None:
        return 1.0, None
    if units == "auto":
        unit, why = guess_unit(film.skeleton.height)
        return UNITS[unit], f"units: {UNIT_WORDS[unit]} (auto: {why})"
    if units not in UNITS:
        raise ScaleError(f"unknown units {units!r}; expected cm, m, in or auto")
    return UNITS[units], f"units: {UNIT_WORDS[units]} (scaled by {UNITS[units]:g})"


def scaled_skeleton(skeleton: Skeleton, s: float) -> Skeleton:
    """The same figure ``s`` times as large: positions, tips and box sections; angles and
    limit frames do not change with size."""
    specs = [
        replace(
            sp,
            position=tuple(np.multiply(sp.position, s)),
            tip=None if sp.tip is None else tuple(np.multiply(sp.tip, s)),
        )
        for sp in skeleton.specs
    ]
    ends = skeleton.box_ends * s
    placed = ~((ends[:, 0] == 0).all(axis=1) & (skeleton.box_ends[:, 1] == skeleton.segment_vectors).all(axis=1))
    shapes = {
        n: SegmentShape(
            float(w * s), float(d * s), *((tuple(ends[i, 0]), tuple(ends[i, 1])) if placed[i] else (None, None))
        )
        for i, (n, (w, d)) in enumerate(zip(skeleton.names, skeleton.segment_shapes))
    }
    return Skeleton(specs, shapes, source=skeleton.source)


def scaled_film(film: Film, s: float) -> Film:
    """``film`` with its figure and its root path ``s`` times as large (poses unchanged)."""
    s = check_scale(s)
    if s == 1.0:
        return film
    with np.errstate(over="ignore", invalid="ignore"):
        biggest = (
            max(
                float(np.abs(film.skeleton.rest_positions).max(initial=0.0)), float(np.abs(film.roots).max(initial=0.0))
            )
            * s
        )
    if not biggest <= MAX_COORDINATE:
        raise ScaleError(
            f"scale {s:g} puts the figure beyond ±{MAX_COORDINATE:g}, the largest coordinate this program takes"
        )
    sk = scaled_skeleton(film.skeleton, s)
    # a figure file on disk is the unscaled figure: the scaled one travels with the film
    return Film(
        sk,
        film.roots * s,
        film.angles.copy(),
        film.keys.copy(),
        film.fps,
        "embedded",
        shifts=None if film.shifts is None else film.shifts * s,
    )
