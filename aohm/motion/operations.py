"""The primitive operations a menu command is made of (thesis section 3.2.1, eq. list
"Translation T, Rotation R, Position P", and section 4.1.4 PRIMITIVE-OPER).

* ``Rotation(joint, axis, angle)`` — axis 1 = θ, 2 = φ, 3 = ψ (docs/design.md section 3; the thesis
  had only 1 and 2), or an anatomical axis ("flexion", "abduction", "rotation", ...:
  aohm.model.anatomy), the joint's other anatomical axes held. Relative adds ``angle`` to the
  joint's current value, absolute sets it.
* ``Translation(x, y, z)`` — the whole body. Relative moves the root by (x, y, z), absolute puts
  the root at that world point.
* ``Positioning(joint, x, y, z)`` — the joint to a goal through the reach solver (thesis 3.2.2).
  Absolute: (x, y, z) is the world goal; relative: the goal is the joint's current world position
  plus (x, y, z).
* ``Call(command)`` — run another menu command, with its current (possibly changed) values.
* ``Support(joints)`` — place the body on what supports it:
  the lowest of the named joints' segments (or end-effectors) is put on the floor, and those of
  them that were on the floor when the command started keep their place on it.

Each operation is an immutable value; its ``parameters`` are the numbers CHANGE-PAR edits
(thesis Fig. B.9) and ``with_parameters`` gives a copy with new ones. Running an operation is
:func:`aohm.motion.command.apply_operation`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, ClassVar

import numpy as np

from aohm.errors import AohmError
from aohm.model.anatomy import AXIS_WORDS
from aohm.policy import MAX_ANGLE, MAX_COORDINATE

AXES = {1: "θ", 2: "φ", 3: "ψ"}
#: an anatomical axis may stand for the axis number (aohm.model.anatomy): flexion, abduction, ...
ANATOMICAL_AXES = AXIS_WORDS


class ParameterError(AohmError):
    """Wrong number or kind of parameters given to an operation (CHANGE-PAR, recorder)."""


def _finite(values, count: int, what: str) -> tuple[float, ...]:
    try:
        vals = tuple(float(v) for v in np.asarray(values, float).ravel())
    except (TypeError, ValueError):
        raise ParameterError(f"{what}: parameters must be numbers, not {values!r}") from None
    if len(vals) != count:
        raise ParameterError(f"{what} takes {count} parameter{'s' if count > 1 else ''}, got {len(vals)}")
    if not all(np.isfinite(vals)):
        raise ParameterError(f"{what}: parameters must be finite numbers, not {vals}")
    return vals


class ValueOutOfRange(ParameterError):
    """An operation whose result would leave the finite numbers a pose may hold (a translation
    by 1e308 twice overflows to infinity): refused, naming the joint and the value."""


def check_place(where, what: str) -> np.ndarray:
    """``where`` (x, y, z cm) as an array, if every coordinate is finite and within
    ±MAX_COORDINATE; else ValueOutOfRange naming ``what`` and the value."""
    v = np.asarray(where, float)
    with np.errstate(invalid="ignore"):
        ok = bool(np.all(np.abs(v) <= MAX_COORDINATE))
    if not ok:
        bad = v.ravel()[int(np.argmax(~(np.abs(v.ravel()) <= MAX_COORDINATE)))]
        raise ValueOutOfRange(
            f"{what} would be at {_show(v)}: {bad:g} is beyond ±{MAX_COORDINATE:g} cm, "
            "the largest coordinate a pose may hold"
        )
    return v


def check_angles(joint: str, state) -> np.ndarray:
    """A joint state (θ, φ, ψ degrees) if every value is within ±MAX_ANGLE (NaN and infinity
    are not); else ValueOutOfRange naming the joint and the values."""
    v = np.asarray(state, float)
    if not all(abs(x) <= MAX_ANGLE for x in v.ravel().tolist()):  # plain floats: this runs per step
        raise ValueOutOfRange(
            f"{joint}: the rotation would leave the angles a joint may hold (θ, φ, ψ = "
            f"{_show(v)}; each within ±{MAX_ANGLE:g}°)"
        )
    return v


def translated_root(root, op: "Translation") -> np.ndarray:
    """Where a translation puts the root (checked: see :func:`check_place`)."""
    with np.errstate(over="ignore", invalid="ignore"):
        new = np.asarray(root, float) + op.vector if op.relative else op.vector.copy()
    return check_place(new, "the body (root)")


def _show(v) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in np.asarray(v, float).ravel()) + ")"


@dataclass(frozen=True)
class Rotation:
    joint: str
    axis: int | str  # 1 θ, 2 φ, 3 ψ, or an anatomical axis ("flexion": the joint's others held)
    angle: float  # degrees
    relative: bool = True

    kind = "rotate"

    def __post_init__(self):
        if self.axis not in AXES and self.axis not in ANATOMICAL_AXES:
            raise ParameterError(
                f"rotation axis must be 1 (θ), 2 (φ), 3 (ψ) or an anatomical axis "
                f"({', '.join(ANATOMICAL_AXES)}), not {self.axis!r}"
            )

    @property
    def anatomical(self) -> bool:
        return isinstance(self.axis, str)

    @property
    def parameters(self) -> tuple[float, ...]:
        return (self.angle,)

    def with_parameters(self, values) -> "Rotation":
        (a,) = _finite(values, 1, f"rotation of {self.joint}")
        return replace(self, angle=a)

    def describe(self) -> str:
        how = "by" if self.relative else "to"
        axis = self.axis if isinstance(self.axis, str) else AXES.get(self.axis, str(self.axis))
        return f"rotate {self.joint} {axis} {how} {self.angle:g}°"


class _PointOperation:
    """What a translation and a positioning share: three numbers x, y, z (cm) as parameters."""

    # the fields and names each kind defines
    x: float
    y: float
    z: float
    relative: bool
    __dataclass_fields__: ClassVar[dict[str, Any]]  # each kind is a dataclass (replace() below)

    @property
    def _what(self) -> str:  # the words of a refusal ("translation", "positioning of RWRIST")
        raise NotImplementedError

    @property
    def _verb(self) -> str:  # the words of describe() ("translate", "position RWRIST")
        raise NotImplementedError

    @property
    def parameters(self) -> tuple[float, ...]:
        return (self.x, self.y, self.z)

    @property
    def vector(self) -> np.ndarray:
        return np.array(self.parameters)

    def with_parameters(self, values):
        x, y, z = _finite(values, 3, self._what)
        return replace(self, x=x, y=y, z=z)

    def describe(self) -> str:
        how = "by" if self.relative else "to"
        return f"{self._verb} {how} ({self.x:g}, {self.y:g}, {self.z:g}) cm"


@dataclass(frozen=True)
class Translation(_PointOperation):
    x: float
    y: float
    z: float
    relative: bool = True

    kind = "translate"
    joint = None
    _what = "translation"
    _verb = "translate"


@dataclass(frozen=True)
class Positioning(_PointOperation):
    joint: str
    x: float
    y: float
    z: float
    relative: bool = False

    kind = "position"

    @property
    def _what(self) -> str:
        return f"positioning of {self.joint}"

    @property
    def _verb(self) -> str:
        return f"position {self.joint}"


@dataclass(frozen=True)
class Call:
    command: str

    kind = "call"
    joint = None
    relative = True

    @property
    def parameters(self) -> tuple[float, ...]:
        return ()

    def with_parameters(self, values) -> "Call":
        if len(np.asarray(values, float).ravel()):
            raise ParameterError(f"a call of {self.command} has no parameters to change")
        return self

    def describe(self) -> str:
        return f"call {self.command}"


@dataclass(frozen=True)
class Support:
    joints: tuple[str, ...]

    kind = "support"
    joint = None
    relative = True

    def __post_init__(self):
        names = tuple(str(j) for j in (self.joints if not isinstance(self.joints, str) else (self.joints,)))
        if not names:
            raise ParameterError("support names no joint: give the joints that hold the body up")
        object.__setattr__(self, "joints", names)

    @property
    def parameters(self) -> tuple[float, ...]:
        return ()

    def with_parameters(self, values) -> "Support":
        if len(np.asarray(values, float).ravel()):
            raise ParameterError(f"support on {' '.join(self.joints)} has no parameters to change")
        return self

    def describe(self) -> str:
        return f"support {' '.join(self.joints)}"


Operation = Rotation | Translation | Positioning | Call | Support
