"""Benchmarks (not tests): ``aohm bench [fk|ik|bvh|interp|render|motion|all]``.

Each topic is a module here with ``run() -> list[Result]``; peers (ikpy, bvhio) run in the same
process, on the same inputs, so ratios compare like with like. ``ratio`` > 1 means AOHM is
faster (docs/design.md section 4). A timed figure is the minimum of repeated runs, with the
median beside it, and a peer is timed interleaved with ours (``aohm.bench.timing``).
"""

from __future__ import annotations

import os
import platform
from dataclasses import asdict, dataclass

import numpy as np

from aohm.bench.targets import target_met
from aohm.bench.timing import Timing, measure

TOPICS = (
    "fk",
    "ik",
    "bvh",
    "interp",
    "motion",
    "fidelity",
    "render",
    "ui",
    "staples",
    "reduce",
    "live",
    "reliability",
    "start",
)


@dataclass
class Result:
    """One figure. Work that could not run (a missing capture, no display) is ``skipped`` with
    the reason and has no value; ``met`` judges the value against ``target`` (aohm.bench.targets)."""

    name: str
    value: float | None
    unit: str
    peer: str | None = None
    peer_value: float | None = None
    ratio: float | None = None
    target: str | None = None
    note: str | None = None
    skipped: str | None = None
    median: float | None = None  # a timed figure: value is the fastest run, this the median run
    peer_median: float | None = None

    def __post_init__(self):
        # a figure that is not a number was not measured: say so instead of printing 'nan'
        if self.skipped is None and (self.value is None or not np.isfinite(self.value)):
            reason = self.note or "not measured"
            self.skipped = reason[len("skipped: ") :] if reason.startswith("skipped: ") else reason
            self.note = None
        if self.skipped is not None:
            self.value = self.median = None

    @classmethod
    def timed(
        cls,
        name: str,
        timing: Timing,
        unit: str,
        scale: float = 1.0,
        peer: str | None = None,
        peer_timing: Timing | None = None,
        **kw,
    ) -> Result:
        """A figure from a :class:`Timing` (seconds × ``scale`` in ``unit``): the minimum is the
        value the target judges, the median is kept beside it; with a peer timed in the same loop
        the ratio is the ratio of the minima."""
        if peer_timing is not None:
            kw.update(
                peer_value=peer_timing.min * scale,
                peer_median=peer_timing.median * scale,
                ratio=peer_timing.min / timing.min if timing.min > 0 else None,
            )
        return cls(name, timing.min * scale, unit, peer, median=timing.median * scale, **kw)

    @property
    def spread(self) -> float | None:
        """|median / value − 1| of a timed figure (how noisy the runs were), else None."""
        if self.median is None or not self.value:
            return None
        return abs(self.median / self.value - 1.0)  # a rate's median is below its best, a time's above

    @property
    def met(self) -> bool | None:
        """True / False against the target; None with no target, when skipped or not judgeable."""
        return None if self.skipped else target_met(self.target, self.value, self.unit, self.ratio)

    def as_dict(self) -> dict:
        return {**asdict(self), "met": self.met, "spread": self.spread}


def machine() -> str:
    return f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}"


def median_time(fn, repeat: int = 7, number: int = 1) -> float:
    """Median wall time of ``fn()`` in seconds over ``repeat`` runs of ``number`` calls. A figure
    judged against a target uses :func:`aohm.bench.timing.measure` instead (its minimum)."""
    return measure(fn, repeat, number).median
