"""Timings that hold on a noisy machine.

A figure is the work repeated: ``measure`` runs it ``repeat`` times (each run ``number`` calls)
and keeps the minimum and the median. The minimum is the figure judged against a target — it is
the run the rest of the machine disturbed least, so it moves least from one ``aohm bench`` to the
next — and the median with the spread (median / minimum − 1) says how noisy the machine was.
A peer is timed *interleaved* with our work (``measure_pair``: ours, peer, ours, peer, …), so a
burst of load elsewhere slows both and the ratio of their minima stays put.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Timing:
    """Seconds per call: the fastest run and the median run."""

    min: float
    median: float

    @property
    def spread(self) -> float:
        """median / min − 1 (0.1 is a median 10 % slower than the fastest run)."""
        return self.median / self.min - 1.0 if self.min > 0 else 0.0

    def per(self, n: float) -> Timing:
        """The same timing divided among ``n`` items (seconds per goal, per frame)."""
        return Timing(self.min / n, self.median / n)


def _one(fn, number: int, clock) -> float:
    t0 = clock()
    for _ in range(number):
        fn()
    return (clock() - t0) / number


def measure(fn, repeat: int = 7, number: int = 1, clock=time.perf_counter) -> Timing:
    """Minimum and median seconds per call of ``fn()`` over ``repeat`` runs of ``number`` calls."""
    if repeat < 1 or number < 1:
        raise ValueError("repeat and number must be at least 1")
    runs = [_one(fn, number, clock) for _ in range(repeat)]
    return Timing(float(np.min(runs)), float(np.median(runs)))


def measure_pair(
    ours, peer, repeat: int = 7, number: int = 1, peer_number: int | None = None, clock=time.perf_counter
) -> tuple[Timing, Timing]:
    """Our work and the peer's, run in turn in the same loop (ours first in every round), so
    both see the same machine; their ratio is ``peer.min / ours.min`` (see :func:`ratio`)."""
    if repeat < 1 or number < 1 or (peer_number is not None and peer_number < 1):
        raise ValueError("repeat and number must be at least 1")
    a, b = [], []
    for _ in range(repeat):
        a.append(_one(ours, number, clock))
        b.append(_one(peer, number if peer_number is None else peer_number, clock))
    return Timing(float(np.min(a)), float(np.median(a))), Timing(float(np.min(b)), float(np.median(b)))


def ratio(ours: Timing, peer: Timing) -> float:
    """How many times faster we are, from the two minima (> 1: we are faster)."""
    return peer.min / ours.min
