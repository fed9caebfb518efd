"""Numbers as the reach computes them: one formula for one goal and for many.

A vector is a tuple of its three components, a 3×3 matrix a tuple of three rows. A component
is a Python float (one goal: a drag step, a menu command, where numpy would spend its time in
call overhead) or a numpy array (many goals at once: spline paths, the envelope), and the
formulas written on components (``limb.hang_frame``, ``swivel_math``) run on either; the
backend (:data:`FLOATS` or :data:`ARRAYS`) only says which sqrt, atan2 and select to use.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from aohm.model.rotation import wrap_radians, zyz_entries

_PI, _TAU = math.pi, 2.0 * math.pi


def _where(c, a, b):
    return a if c else b


def _pos(x):
    return x if x > 0.0 else 0.0


def _clip(x, lo, hi):
    return lo if x < lo else (hi if x > hi else x)


def _not(x):
    return not x


def _wrap(a):
    return (a + _PI) % _TAU - _PI


#: The backend of one goal: Python floats and bools. (A namespace, not a class of static
#: methods: its functions are found in one dictionary look-up, which a single solve notices.)
FLOATS = SimpleNamespace(
    sqrt=math.sqrt,
    atan2=math.atan2,
    acos=math.acos,
    cos=math.cos,
    sin=math.sin,
    hypot=math.hypot,
    degrees=math.degrees,
    nan=math.nan,
    where=_where,
    pos=_pos,
    clip=_clip,
    not_=_not,
    any=bool,
    wrap=_wrap,
)

#: The backend of many goals: numpy arrays (broadcasting as numpy does).
ARRAYS = SimpleNamespace(
    sqrt=np.sqrt,
    atan2=np.arctan2,
    acos=np.arccos,
    cos=np.cos,
    sin=np.sin,
    hypot=np.hypot,
    degrees=np.degrees,
    nan=np.nan,
    where=np.where,
    pos=lambda x: np.maximum(x, 0.0),
    clip=np.clip,
    not_=np.logical_not,
    any=np.any,
    wrap=wrap_radians,
)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def mat_mul(a, b):
    """a · b for matrices as rows."""
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = a
    (b00, b01, b02), (b10, b11, b12), (b20, b21, b22) = b
    return (
        (a00 * b00 + a01 * b10 + a02 * b20, a00 * b01 + a01 * b11 + a02 * b21, a00 * b02 + a01 * b12 + a02 * b22),
        (a10 * b00 + a11 * b10 + a12 * b20, a10 * b01 + a11 * b11 + a12 * b21, a10 * b02 + a11 * b12 + a12 * b22),
        (a20 * b00 + a21 * b10 + a22 * b20, a20 * b01 + a21 * b11 + a22 * b21, a20 * b02 + a21 * b12 + a22 * b22),
    )


def mat_vec(a, v):
    """a · v."""
    return (
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    )


def mat_tvec(a, v):
    """aᵀ · v."""
    return (
        a[0][0] * v[0] + a[1][0] * v[1] + a[2][0] * v[2],
        a[0][1] * v[0] + a[1][1] * v[1] + a[2][1] * v[2],
        a[0][2] * v[0] + a[1][2] * v[1] + a[2][2] * v[2],
    )


def swing_rows(theta, phi, psi, xp):
    """S(θ, φ, ψ) = Rz(φ) · Ry(θ) · Rz(ψ − φ) as rows (``aohm.model.rotation.zyz_entries``)."""
    g = psi - phi
    e = zyz_entries(xp.cos(phi), xp.sin(phi), xp.cos(theta), xp.sin(theta), xp.cos(g), xp.sin(g))
    return e[0:3], e[3:6], e[6:9]


def rows_of(m) -> tuple:
    """A constant matrix (3, 3) as rows of floats."""
    return tuple(tuple(float(x) for x in row) for row in np.asarray(m))
