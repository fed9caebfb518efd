"""Film edits for flight (``aohm.interp.flight``): mark the gap at the current frame in the air,
and make the film's flights follow gravity (``aohm fly``).

Both are one undo step (``FilmEdit``) and keep the frame on show. A gap marked in the air is
evaluated by the live inbetweener with the centre of mass on gravity's parabola from the flight's
take-off key to its landing key, so every later edit of its keys keeps it ballistic.
"""

from __future__ import annotations

import numpy as np

from aohm.editor.commands import FilmEdit
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.interp.flight import FlightReport, fly


def gap_at(film, number: int) -> int:
    """The 0-based frame of the key that starts the gap frame ``number`` (1-based) lies in; a key
    starts its own gap. AohmError outside the keys (before the first, at or after the last)."""
    kf = np.flatnonzero(film.keys)
    i = number - 1
    if len(kf) < 2 or i < kf[0] or i >= kf[-1]:
        raise AohmError(f"frame {number} is not in a gap between two key-frames")
    return int(kf[np.searchsorted(kf, i, side="right") - 1])


class SetFlight(FilmEdit):
    """Mark the gap that frame ``number`` lies in as in the air (or on the ground again)."""

    def __init__(self, session: Session, number: int, on: bool = True):
        self.number, self.on = number, on
        super().__init__(session, f"gap at frame {number} {'in the air' if on else 'on the ground'}")

    def _make(self, snap):
        key = gap_at(snap.film, self.number)
        snap.film.flight[key] = self.on
        snap.film.mark(key)
        return snap


class Fly(FilmEdit):
    """FLY: every flight of the film (frames off the floor from a take-off to a landing, and the
    gaps marked in the air) follows gravity; the keys in the air are moved onto the parabola, or
    with ``keep_keys`` kept while the flight's time is adjusted to them."""

    def __init__(self, session: Session, keep_keys: bool = False):
        self.keep_keys = keep_keys
        self.report = FlightReport()
        super().__init__(session, "fly (keys in the air kept, the flight retimed)" if keep_keys else "fly")

    def _make(self, snap):
        film, self.report = fly(snap.film, keep_keys=self.keep_keys)
        if not self.report.flights:
            raise AohmError("no flight: every frame touches the floor, or no stretch off it rises 10 cm")
        film.stale = []  # evaluated whole by fly: nothing for the edit's settle to do
        snap.film = film
        if snap.current:
            snap.current = min(snap.current, len(film))
            snap.pose = film.load_frame(snap.current)
        return snap

    def summary(self) -> str:
        return "; ".join(self.report.lines())
