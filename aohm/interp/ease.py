"""Ease in / ease out within a gap: speed up from the first key, slow down into the next.

Constant acceleration, constant speed, constant deceleration (Parent, *Computer Animation*,
section 3.2, "ease-in/ease-out by constant acceleration"): with ``ease_in`` the fraction of the
gap spent accelerating away from the gap's first key and ``ease_out`` the fraction spent
decelerating into the gap's last key, the distance travelled is

    v0 = 2 / (1 + k2 − k1),  k1 = ease_in, k2 = 1 − ease_out
    d(u) = v0 u² / (2 k1)                                  for u < k1
         = v0 k1 / 2 + v0 (u − k1)                         for k1 ≤ u ≤ k2
         = 1 − v0 (1 − u)² / (2 (1 − k2))                  for u > k2

d(0) = 0, d(1) = 1, monotone, velocity continuous. (0, 0) is no easing at all.
"""

from __future__ import annotations

import numpy as np

from aohm.interp.timing import InterpolationError


def ease_table(ease, gaps: int) -> np.ndarray | None:
    """Validate ``ease`` (None, one (in, out) pair, or one pair per gap) into (G, 2) or None."""
    if ease is None:
        return None
    try:
        e = np.asarray(ease, float)
    except (TypeError, ValueError):
        raise InterpolationError(f"ease: expected (ease_in, ease_out) pairs of numbers, not {ease!r}") from None
    if e.shape == (2,):
        e = np.broadcast_to(e, (gaps, 2))
    if e.shape != (gaps, 2):
        raise InterpolationError(f"ease: give one (ease_in, ease_out) pair or one per gap ({gaps})")
    if not np.isfinite(e).all() or (e < 0).any() or (e.sum(axis=1) > 1 + 1e-12).any():
        raise InterpolationError("ease: ease_in and ease_out are fractions of the gap, each ≥ 0, together at most 1")
    return np.array(e)


def eased(u: np.ndarray, ease_in: np.ndarray, ease_out: np.ndarray) -> np.ndarray:
    """d(u) per frame; ease_in / ease_out broadcast against u."""
    u = np.asarray(u, float)
    k1 = np.broadcast_to(np.asarray(ease_in, float), u.shape)
    k2 = 1.0 - np.broadcast_to(np.asarray(ease_out, float), u.shape)
    v0 = 2.0 / (1.0 + k2 - k1)
    with np.errstate(all="ignore"):  # the branch of a zero-length phase is never selected
        start = v0 * u * u / (2 * np.where(k1 > 0, k1, 1.0))
        end = 1.0 - v0 * (1 - u) ** 2 / (2 * np.where(k2 < 1, 1 - k2, 1.0))
    middle = v0 * k1 / 2 + v0 * (u - k1)
    out = np.where(u < k1, start, np.where(u > k2, end, middle))
    out = np.where(u <= 0, 0.0, np.where(u >= 1, 1.0, out))
    return out
