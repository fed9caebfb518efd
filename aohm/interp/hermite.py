"""The cubic Hermite segment of thesis section 3.2.3, eqs. 7–13.

x(t) = a t³ + b t² + c t + d, 0 ≤ t ≤ 1, with x(0), x(1) the end points and x'(0), x'(1) the
tangents the animator gives:

    a = 2 x(0) − 2 x(1) + x'(0) + x'(1)      (10)
    b = −3 x(0) + 3 x(1) − 2 x'(0) − x'(1)   (11)
    c = x'(0)                                 (12)
    d = x(0)                                  (13)

The same segment serves the Kochanek–Bartels key splines and the animator's joint paths.
"""

from __future__ import annotations

import numpy as np


def coefficients(x0, x1, dx0, dx1):
    """(a, b, c, d) of eqs. 10–13; arrays broadcast."""
    x0, x1, dx0, dx1 = (np.asarray(v, float) for v in (x0, x1, dx0, dx1))
    a = 2 * x0 - 2 * x1 + dx0 + dx1
    b = -3 * x0 + 3 * x1 - 2 * dx0 - dx1
    return a, b, dx0, x0


def evaluate(x0, x1, dx0, dx1, t):
    """x(t) (eqs. 7–9, Horner form); ``t`` broadcasts against the leading axes of the points."""
    a, b, c, d = coefficients(x0, x1, dx0, dx1)
    t = np.asarray(t, float)
    t = t.reshape(t.shape + (1,) * (a.ndim - t.ndim)) if a.ndim > t.ndim else t
    return ((a * t + b) * t + c) * t + d


def derivative(x0, x1, dx0, dx1, t):
    """x'(t) = 3 a t² + 2 b t + c."""
    a, b, c, _ = coefficients(x0, x1, dx0, dx1)
    t = np.asarray(t, float)
    t = t.reshape(t.shape + (1,) * (a.ndim - t.ndim)) if a.ndim > t.ndim else t
    return (3 * a * t + 2 * b) * t + c
