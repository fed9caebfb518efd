"""What one reach solve found (``LimbSolve``) and its swivel intervals, for the batched and
the single-goal paths alike.

The circles and their intervals cost a single solve more than the solve itself (a drag step
never reads them), so a solve hands them over as :class:`SwivelSets`: the batched path's are
the pieces it cut anyway (:class:`CutCircles`), the single-goal path's cut the circle on first
use (``reach_one``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.kinematics.limb import Limb
from aohm.kinematics.reasons import NO_CIRCLE, OK
from aohm.kinematics.swivel import ElbowCircle, Pieces, merged_intervals


@dataclass
class GoalCircle:
    """One goal's elbow circle and the frame it lies in: ``axis`` (ŵ), ``e1``, ``e2`` (3,) in U's
    limit frame, ``frame`` that frame in world (3, 3), ``origin`` U in world (3,); cos β, sin β."""

    frame: np.ndarray
    origin: np.ndarray
    axis: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    cb: float
    sb: float


class SwivelSets:
    """The elbow circles of a solve's goals and their swivel intervals."""

    def circle(self, i: int) -> GoalCircle:
        raise NotImplementedError

    def flags(self, i: int, which: str):
        """Goal i's pieces (starts, stops, flags): "feasible" (ARC1 ∩ ARC2), "twist" (ARC1) or
        "patch" (ARC2)."""
        raise NotImplementedError


@dataclass
class LimbSolve:
    """Everything one solve found, for N goals (one goal: N = 1)."""

    limb: Limb
    alpha: np.ndarray  # (N,) the chosen swivel, radians (NaN where none)
    ok: np.ndarray  # (N,) bool
    code: np.ndarray  # (N,) reason codes (aohm.kinematics.reasons)
    angles: np.ndarray  # (N, J, 3) the new angles (the input where not ok)
    dist: np.ndarray | tuple[float, ...]  # (N,) each goal's distance from U, cm
    swivels: SwivelSets  # the circles and their intervals
    #: one goal: where the end joint lands, (x, y, z) from the limb's own forward kinematics
    #: (None from the batched path)
    achieved: tuple | None = None


@dataclass
class CutCircles(SwivelSets):
    """The batched path's circles and the pieces it cut."""

    limb: Limb
    circles: ElbowCircle
    pieces: Pieces
    frames: np.ndarray  # (N, 3, 3) U's limit frame in world
    origin: np.ndarray  # (N, 3) U in world

    def circle(self, i: int) -> GoalCircle:
        c = self.circles
        return GoalCircle(
            self.frames[i],
            self.origin[i],
            c.vector("axis", i),
            c.vector("e1", i),
            c.vector("e2", i),
            c.number("cb", i),
            c.number("sb", i),
        )

    def flags(self, i: int, which: str):
        p = self.pieces
        f = p.patch_row(self.limb, i) if which == "patch" else {"feasible": p.feasible, "twist": p.twist}[which][i]
        return p.starts[i], p.stops[i], f


def intervals(sol: LimbSolve, i: int = 0, which: str = "feasible") -> list[tuple[float, float]]:
    """Goal i's swivel intervals: "feasible" (ARC1 ∩ ARC2), "twist" (ARC1) or "patch" (ARC2)."""
    code = int(sol.code[i])
    if code in NO_CIRCLE or (code != OK and which == "feasible"):
        return []
    starts, stops, flags = sol.swivels.flags(i, which)
    return merged_intervals(starts, stops, [bool(f) and e > s for f, s, e in zip(flags, starts, stops)])
