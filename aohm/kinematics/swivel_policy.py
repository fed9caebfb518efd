"""Which swivel a two-segment reach takes (the elbow's or the knee's place on its circle about
the upper joint → goal axis; docs/design.md section 3 "Reach"), read once from what a caller gives:

* ``"closest"`` — the feasible swivel nearest the pose as it is (a drag, a path);
* ``"largest"`` — the middle of the widest feasible interval (IKAN's choose_largest_range);
* a number — that swivel angle in degrees (α = 0 where the middle joint goes when the limb
  bends from rest), or one per goal: (n,), given as (n, 1) when n is 3;
* a point x y z — a pole target the middle joint turns towards, or one per goal (n, 3).

The solvers (``reach``, ``reach_one``, ``free_limb``, ``positioning``) take a
:class:`SwivelPolicy` or anything :meth:`SwivelPolicy.parse` reads; a policy passes through
unchanged, so a dispatcher parses once and the solver it calls does not parse again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from aohm.kinematics.reasons import GoalError

CLOSEST, LARGEST, ANGLE, POLE = "closest", "largest", "angle", "pole"


@dataclass(frozen=True, eq=False)
class SwivelPolicy:
    kind: str  # closest | largest | angle | pole
    #: angle: degrees, () or (n,); pole: world cm, (3,) or (n, 3); None for closest, largest
    value: np.ndarray | None = None

    @classmethod
    def parse(cls, swivel, n: int = 1) -> "SwivelPolicy":
        """The policy of ``swivel`` for n goals; GoalError for anything else (an unknown word,
        a shape that fits neither angles nor pole targets of n goals, a value not finite)."""
        if isinstance(swivel, SwivelPolicy):
            swivel._check(n)
            return swivel
        if isinstance(swivel, str):
            if swivel == CLOSEST:
                return _CLOSEST
            if swivel == LARGEST:
                return _LARGEST
            raise GoalError(
                f"unknown swivel policy {swivel!r}: closest, largest, an angle in degrees or a pole target x y z"
            )
        if isinstance(swivel, (int, float)) and not isinstance(swivel, bool):  # the common case, cheaply
            if not math.isfinite(swivel):
                raise GoalError(f"the swivel angle must be a finite number, not {swivel!r}")
            return cls(ANGLE, np.asarray(float(swivel)))
        try:
            sw = np.asarray(swivel, float)
        except (TypeError, ValueError):
            raise GoalError(
                f"a swivel is closest, largest, an angle in degrees or a pole target x y z, not {swivel!r}"
            ) from None
        if sw.shape == (3,) or (sw.ndim == 2 and sw.shape in ((n, 3), (1, 3))):
            kind = POLE
        elif sw.ndim == 0:
            kind = ANGLE
        elif sw.shape in ((n,), (n, 1), (1,), (1, 1)):
            kind, sw = ANGLE, sw.reshape(-1)
        else:
            raise GoalError(
                f"a swivel is closest, largest, an angle in degrees, {n} angles, a pole target "
                f"x y z or {n} of them; not an array of shape {sw.shape}"
            )
        if not np.all(np.isfinite(sw)):
            raise GoalError(f"a swivel must be finite, not {sw.tolist()}")
        return cls(kind, sw)

    def _check(self, n: int) -> None:
        v = self.value
        if v is None or v.ndim == 0 or v.shape == (3,) or len(v) in (1, n):
            return
        raise GoalError(f"a swivel given for {len(v)} goals, not {n}")

    def _given(self) -> np.ndarray:
        """The value of an angle or pole policy (closest and largest have none)."""
        if self.value is None:
            raise ValueError(f"a {self.kind} swivel has no value")
        return self.value

    def angles(self, n: int) -> np.ndarray:
        """An angle policy's swivels in radians, one per goal (n,)."""
        return np.broadcast_to(np.radians(self._given().reshape(-1)), (n,)).astype(float)

    def poles(self, n: int) -> np.ndarray:
        """A pole policy's targets (n, 3), world cm."""
        return np.broadcast_to(self._given().reshape(-1, 3), (n, 3))

    def angle(self) -> float:
        """A single goal's swivel angle in degrees."""
        return float(self._given().reshape(-1)[0])

    def pole(self) -> np.ndarray:
        """A single goal's pole target (3,), world cm."""
        return self._given().reshape(-1, 3)[0]


_CLOSEST = SwivelPolicy(CLOSEST)
_LARGEST = SwivelPolicy(LARGEST)

__all__ = ["SwivelPolicy", "CLOSEST", "LARGEST", "ANGLE", "POLE"]
