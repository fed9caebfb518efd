"""Why a goal is out of a limb's reach: the solver's reason codes and their text in the
animator's words (too far by how many cm, too close, the middle joint's flexion
limit, or no swivel inside the limits)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from aohm.errors import AohmError
from aohm.kinematics.triangle import triangle

if TYPE_CHECKING:
    from aohm.kinematics.solution import LimbSolve


class GoalError(AohmError):
    """A goal or option the solver cannot take (NaN, infinite, the wrong shape)."""


OK, TOO_FAR, TOO_CLOSE, FLEXION, NO_PATCH, NO_TWIST, NO_BOTH = range(7)
#: No elbow circle at all: no swivel intervals of any kind.
NO_CIRCLE = (TOO_FAR, TOO_CLOSE, FLEXION)


def reason_text(sol: LimbSolve, i: int = 0) -> str | None:
    """Why goal i is out of reach, in the animator's words (None if it was reached)."""
    limb, code = sol.limb, int(sol.code[i])
    up, mid, end = limb.names
    d = float(sol.dist[i])
    if code == OK:
        return None
    if code == TOO_FAR:
        return (
            f"too far by {d - limb.reach:.4g} cm: the goal is {d:.4g} cm from {up}, "
            f"the {up}-{mid}-{end} limb reaches {limb.reach:.4g} cm"
        )
    if code == TOO_CLOSE:
        near = abs(limb.upper_length - limb.lower_length)
        return (
            f"too close by {near - d:.4g} cm: the goal is {d:.4g} cm from {up}, "
            f"the limb folds no closer than {near:.4g} cm"
        )
    if code == FLEXION:
        assert limb.flexion_range is not None  # only a limited middle joint stops a goal by its flexion
        lo, hi = limb.flexion_range
        need = np.degrees(triangle(limb.upper_length, limb.lower_length, d)[0])
        return f"{mid} flexion limit: the goal needs θ = {need:.4g}°, {mid} allows [{lo:g}°, {hi:g}°]"
    lo, hi = np.degrees(limb.psi_range)
    if code == NO_PATCH:
        return f"no swivel inside the limits: the {mid} circle lies outside the {up} limit patch"
    if code == NO_TWIST:
        return f"no swivel inside the limits: every swivel needs {up} twist ψ outside [{lo:g}°, {hi:g}°]"
    return (
        f"no swivel inside the limits: where {up}'s limit patch allows the {mid}, its twist ψ leaves [{lo:g}°, {hi:g}°]"
    )
