"""What one reach solve found (``LimbSolve``) and its swivel intervals, for the batched and
the single-goal paths alike."""

from __future__ import annotations

from aohm.kinematics.reasons import NO_CIRCLE, OK
from aohm.kinematics.swivel import merged_intervals


class LimbSolve:
    """Everything one vectorised solve found, for N goals.

    ``circle``, ``pieces``, ``frames`` (U's limit frame in world, (N, 3, 3)) and ``origin``
    (U in world, (N, 3)) may be built lazily by a single solve, on first use."""

    _lazy = ("circle", "pieces", "frames", "origin")

    def __init__(self, limb, circle, pieces, frames, origin, alpha, ok, code, angles, build=None):
        self.limb = limb
        self.alpha = alpha      # (N,) the chosen swivel (NaN where none)
        self.ok = ok            # (N,)
        self.code = code        # (N,) reason codes
        self.angles = angles    # (N, J, 3) the new angles (the input where not ok)
        self._build = build
        if build is None:
            self.circle, self.pieces, self.frames, self.origin = circle, pieces, frames, origin

    def __getattr__(self, name):  # only called for attributes not yet set
        if name in LimbSolve._lazy and self.__dict__.get("_build") is not None:
            self.circle, self.pieces, self.frames, self.origin = self._build()
            self._build = None
            return getattr(self, name)
        raise AttributeError(name)


def intervals(sol: LimbSolve, i: int = 0, which: str = "feasible") -> list[tuple[float, float]]:
    """Goal i's swivel intervals: "feasible" (ARC1 ∩ ARC2), "twist" (ARC1) or "patch" (ARC2)."""
    raw = sol.__dict__.get("raw_pieces")  # a single solve's pieces, as lists, cut on first use
    if raw is not None and i == 0:
        starts, stops, feasible, patch, twist, code = raw()
        if code in NO_CIRCLE or (code != OK and which == "feasible"):
            return []
        if which == "patch":
            patch = patch()
        flags = {"feasible": feasible, "twist": twist, "patch": patch}[which]
        return merged_intervals(starts, stops, [f and e > s for f, s, e in zip(flags, starts, stops)])
    p = sol.pieces
    code = int(sol.code[i])
    if code in NO_CIRCLE or (code != OK and which == "feasible"):
        return []
    flags = p.patch_row(sol.limb, i) if which == "patch" else {"feasible": p.feasible, "twist": p.twist}[which][i]
    return merged_intervals(p.starts[i], p.stops[i], flags & (p.stops[i] > p.starts[i]))
