"""Kochanek–Bartels splines through the key-frames (Catmull-Rom when t = c = b = 0).

Kochanek & Bartels, "Interpolating Splines with Local Tension, Continuity, and Bias Control",
SIGGRAPH '84. At key i, with neighbours P(i−1), P(i+1):

    outgoing  D_i = (1−t)(1+b)(1−c)/2 · (P_i − P_i−1) + (1−t)(1−b)(1+c)/2 · (P_i+1 − P_i)
    incoming  S_i = (1−t)(1+b)(1+c)/2 · (P_i − P_i−1) + (1−t)(1−b)(1−c)/2 · (P_i+1 − P_i)

and gap i is the Hermite segment (eqs. 10–13) from P_i to P_i+1 with tangents D_i, S_i+1.
Gaps of different lengths (N_i = n_i + 1 frames) get the paper's speed correction
D_i · 2N_i / (N_i−1 + N_i), S_i · 2N_i−1 / (N_i−1 + N_i), so the motion does not jerk at a key.
The first and last keys use a mirrored neighbour (P_−1 = 2P_0 − P_1), i.e. a one-sided
difference, so the ends are neither flat nor overshooting.

``clamp`` (the default mode's choice) makes the tangents *auto-clamped*, as Blender's default
Bézier keys are: a key that is a local extreme of a channel gets a flat tangent, and elsewhere
the tangent is scaled down until the segment on either side is monotone (Fritsch & Carlson,
"Monotone Piecewise Cubic Interpolation", SIAM J. Numer. Anal. 1980: |tangent| ≤ 3 |secant|).
So no channel overshoots past a key's value — a spline between in-limit keys does not swing
out of a range limit — and a channel equal at two keys holds still between them. One factor
scales a key's incoming and outgoing tangent together, so the curve stays C1 at the key.

Tangent types per key (``aohm.model.gaps.TANGENTS``, a curve editor's words): ``clamp`` may be,
instead of one switch for every key, one *shape* per key (:func:`key_shapes`) — ``CLAMPED``
(auto-clamped), ``FREE`` (the Kochanek–Bartels tangent as it is: its handles are the key's
tension, continuity and bias) or ``FLAT`` (zero: the curve stops at the key). The "linear" and
"stepped" types change the gap a key starts, not its tangent; the stage 1 that knows gaps
(``aohm.interp.pipeline``) applies them through :func:`gap_overrides`.
"""

from __future__ import annotations

import numpy as np

from aohm.interp import hermite
from aohm.interp.timing import InterpolationError
from aohm.model.gaps import TANGENTS

#: the shapes a key's tangent takes (values of the per-key ``clamp`` array)
CLAMPED, FREE, FLAT = 0, 1, 2
_AUTO, _LINEAR, _FLAT, _FREE, _STEPPED = (TANGENTS.index(w) for w in ("auto", "linear", "flat", "free", "stepped"))


def key_shapes(tangent, clamp: bool, n_keys: int):
    """The splines' ``clamp`` argument for keys of these tangent types (codes into TANGENTS, one
    per key, or None): ``clamp`` itself when every key is "auto" (so a film without tangent
    types is evaluated exactly as before), else (K,) shapes. "auto", "linear" and "stepped"
    keys take the film's automatic tangent on the sides a spline still reaches."""
    if tangent is None:
        return clamp
    code = np.asarray(tangent, np.int8).reshape(-1)
    if code.shape != (n_keys,):
        raise InterpolationError(f"tangent: give one tangent type per key-frame ({n_keys}), not {code.size}")
    if ((code < 0) | (code >= len(TANGENTS))).any():
        raise InterpolationError(f"tangent: codes must name one of {', '.join(TANGENTS)}")
    if (code == _AUTO).all():
        return clamp
    out = np.full(n_keys, CLAMPED if clamp else FREE, np.int8)
    out[code == _FREE] = FREE
    out[code == _FLAT] = FLAT
    return out


def gap_overrides(tangent, n_gaps: int):
    """(linear, stepped): (G,) bool, the gaps whose first key is "linear" (eq. 5) or "stepped"
    (held at that key), or (None, None) when there are none."""
    if tangent is None or n_gaps < 1:
        return None, None
    code = np.asarray(tangent, np.int8).reshape(-1)[:n_gaps]
    linear, stepped = code == _LINEAR, code == _STEPPED
    if not (linear.any() or stepped.any()):
        return None, None
    return linear, stepped


def shaped(out, inc, clamped, shapes):
    """Tangents per key shape: the clamped pair where CLAMPED, the raw pair where FREE, zero
    where FLAT. ``clamped`` () -> (out, inc) clamped, called only when a key needs it."""
    if isinstance(shapes, (bool, np.bool_)):
        return clamped() if shapes else (out, inc)
    k = len(out)
    sh = np.asarray(shapes).reshape((k,) + (1,) * (np.ndim(out) - 1))
    if (sh == CLAMPED).any():
        c_out, c_inc = clamped()
        out, inc = np.where(sh == CLAMPED, c_out, out), np.where(sh == CLAMPED, c_inc, inc)
    return np.where(sh == FLAT, 0.0, out), np.where(sh == FLAT, 0.0, inc)


def per_key(value, n_keys: int, name: str) -> np.ndarray:
    """A tension/continuity/bias parameter: one number or one per key-frame, finite."""
    try:
        v = np.asarray(value, float)
    except (TypeError, ValueError):
        raise InterpolationError(f"{name}: expected a number or one number per key-frame, not {value!r}") from None
    if v.ndim == 0:
        v = np.full(n_keys, float(v))
    if v.shape != (n_keys,):
        raise InterpolationError(f"{name}: give one number or one per key-frame ({n_keys}), not {v.size}")
    if not np.isfinite(v).all():
        raise InterpolationError(f"{name}: values must be finite numbers")
    if (np.abs(v) > 1).any():
        raise InterpolationError(f"{name}: values must lie in [-1, 1]")
    return v


def tangents(keys: np.ndarray, frames_per_gap: np.ndarray, tension, continuity, bias, clamp: bool = False):
    """(outgoing D, incoming S), each shaped like ``keys`` (K, ...); ``clamp``: auto-clamped
    (True / False for every key, or per-key shapes: :func:`key_shapes`)."""
    p = np.asarray(keys, float)
    before = np.concatenate([(2 * p[0] - p[1])[None], p[:-1]])  # P_i−1, mirrored at the start
    after = np.concatenate([p[1:], (2 * p[-1] - p[-2])[None]])  # P_i+1, mirrored at the end
    out, inc = kochanek_bartels(p - before, after - p, frames_per_gap, tension, continuity, bias)
    return shaped(out, inc, lambda: _clamped(p, out, inc), clamp)


def kochanek_bartels(back: np.ndarray, ahead: np.ndarray, frames_per_gap, tension, continuity, bias):
    """(D, S) at every key from the differences to the key before (``back``: P_i − P_i−1) and
    after (``ahead``: P_i+1 − P_i), each (K, ...), with the paper's correction for gap lengths.
    The differences may be tangent vectors on a sphere (``aohm.interp.spherical``)."""
    k = len(back)
    shape = (k,) + (1,) * (back.ndim - 1)
    t, c, b = (np.broadcast_to(np.asarray(x, float), (k,)).reshape(shape) for x in (tension, continuity, bias))
    out = (1 - t) * (1 + b) * (1 - c) / 2 * back + (1 - t) * (1 - b) * (1 + c) / 2 * ahead
    inc = (1 - t) * (1 + b) * (1 + c) / 2 * back + (1 - t) * (1 - b) * (1 - c) / 2 * ahead
    n = np.asarray(frames_per_gap, float)
    n_before = np.concatenate([[n[0]], n])  # gap ending at key i (the first key has none)
    n_after = np.concatenate([n, [n[-1]]])  # gap starting at key i
    out = out * (2 * n_after / (n_before + n_after)).reshape(shape)
    inc = inc * (2 * n_before / (n_before + n_after)).reshape(shape)
    return out, inc


def _clamped(p: np.ndarray, out: np.ndarray, inc: np.ndarray):
    """Auto-clamped tangents: flat at a channel's extremes and wherever a neighbouring secant
    is flat, otherwise scaled (one factor per key and channel) so that |D_i| ≤ 3 |P_i+1 − P_i|
    and |S_i| ≤ 3 |P_i − P_i−1| with the secant's sign."""
    secant = np.diff(p, axis=0)  # (K-1, ...) per gap
    ahead = np.concatenate([secant, secant[-1:]])  # the gap a key's D serves
    behind = np.concatenate([secant[:1], secant])  # the gap a key's S serves
    with np.errstate(divide="ignore", invalid="ignore"):
        f_out = np.where(out != 0, 3 * np.abs(ahead) / np.abs(out), np.inf)
        f_inc = np.where(inc != 0, 3 * np.abs(behind) / np.abs(inc), np.inf)
    factor = np.minimum(1.0, np.minimum(f_out, f_inc))
    agree = (out * ahead > 0) & (inc * behind > 0) & (ahead * behind > 0)
    factor = np.where(agree, factor, 0.0)
    return out * factor, inc * factor


def spline_keys(
    keys: np.ndarray,
    gap: np.ndarray,
    u: np.ndarray,
    frames_per_gap: np.ndarray,
    tension=0.0,
    continuity=0.0,
    bias=0.0,
    clamp: bool = False,
) -> np.ndarray:
    """Values (F, ...) at each output frame on the Kochanek–Bartels spline through ``keys``."""
    out, inc = tangents(keys, frames_per_gap, tension, continuity, bias, clamp)
    return hermite.evaluate(keys[gap], keys[gap + 1], out[gap], inc[gap + 1], u)
