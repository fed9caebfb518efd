"""Benchmarks (not tests): ``aohm bench [fk|ik|bvh|interp|render|motion|all]``.

Each topic is a module here with ``run() -> list[Result]``; peers (ikpy, bvhio) run in the same
process, on the same inputs, so ratios compare like with like. ``ratio`` > 1 means AOHM is
faster (docs/design.md section 4).
"""

from __future__ import annotations

import os
import platform
import time
from dataclasses import asdict, dataclass

import numpy as np

from aohm.bench.targets import target_met

TOPICS = ("fk", "ik", "bvh", "interp", "motion", "render", "ui", "staples", "reduce")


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

    def __post_init__(self):
        # a figure that is not a number was not measured: say so instead of printing 'nan'
        if self.skipped is None and (self.value is None or not np.isfinite(self.value)):
            reason = self.note or "not measured"
            self.skipped = reason[len("skipped: "):] if reason.startswith("skipped: ") else reason
            self.note = None
        if self.skipped is not None:
            self.value = None

    @property
    def met(self) -> bool | None:
        """True / False against the target; None with no target, when skipped or not judgeable."""
        return None if self.skipped else target_met(self.target, self.value, self.unit, self.ratio)

    def as_dict(self) -> dict:
        return {**asdict(self), "met": self.met}


def machine() -> str:
    return f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}"


def median_time(fn, repeat: int = 7, number: int = 1) -> float:
    """Median wall time of ``fn()`` in seconds over ``repeat`` runs of ``number`` calls."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return float(np.median(times))
