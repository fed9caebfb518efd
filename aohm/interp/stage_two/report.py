"""What stage 2 did, gap by gap: the contacts it held, the rule that ran, how far a held contact
slid, how far the root was lowered, and which frames it lifted or grounded."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.interp.contacts import describe


@dataclass
class StageTwo:
    planted: list[tuple[str, ...]]  # per gap: the contacts held ("left foot", ...)
    rule: list[str]  # per gap: what ran (see ``rule_of``)
    foot_slide_cm: np.ndarray  # (G,) largest distance of a held contact off its line
    corrected: list[tuple[int, int]] = field(default_factory=list)  # (0-based frame, joint) clamped
    root_lowered_cm: np.ndarray | None = None  # (G,) most the root was lowered for the legs to reach
    lowered_frames: list[int] = field(default_factory=list)  # 0-based frames lowered
    lifted_frames: list[int] = field(default_factory=list)  # swing foot lifted off the floor
    grounded_frames: list[int] = field(default_factory=list)  # body moved to the floor

    def words(self, g: int) -> str:
        """What gap g's stage 2 did, as the animator would say it."""
        if self.planted[g]:
            return describe(list(self.planted[g]))
        return {
            "grounded": "a foot kept on the floor",
            "raised": "kept above the floor",
            "root": "body moved as the keys move it",
            "still": "nothing moves",
        }.get(self.rule[g], self.rule[g])


def rule_of(n_held: int, grounded: bool, root_moved: bool) -> str:
    if n_held:
        return "contacts"
    if grounded:
        return "grounded"
    return "root" if root_moved else "still"


__all__ = ["StageTwo"]
