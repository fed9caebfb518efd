"""The playback clock (ANIMATE, thesis Appendix B): plays a film at its own frames per second.

It ticks a little faster than the film's frames (the interval rounded down) on a precise timer;
each tick asks for the frame due by the clock, so a late tick (a slow redraw) drops a frame
rather than slowing the film, and a 60 fps film is not played at 1000/17 = 58.8 frames/s. The
timeline (:mod:`aohm.ui.timeline`) owns one and shows what it asks for.
"""

from __future__ import annotations

from PySide6.QtCore import QElapsedTimer, QObject, Qt, QTimer, Signal


def tick_interval(fps: float) -> int:
    """Milliseconds between playback ticks: the frame time rounded down, so every frame has a
    tick (16 ms at 60 fps, 8 ms at 120, 40 at 25)."""
    return max(1, int(1000.0 / fps + 1e-9))


def due_frame(start: int, seconds: float, fps: float, frames: int) -> int:
    """The 1-based frame due ``seconds`` after playing from frame ``start`` of a film of
    ``frames`` frames at ``fps``, looping at its end."""
    return (start - 1 + int(seconds * fps)) % frames + 1


class PlaybackClock(QObject):
    """Ticks while it runs (``ticked``); :meth:`due` is the frame due now of a film at an fps
    (read on each tick, so a film changed while it plays plays on at its own speed)."""

    ticked = Signal()

    def __init__(self, parent=None):
        super().__init__(parent)
        self.timer = QTimer(self)
        self.timer.setTimerType(Qt.PreciseTimer)
        self.timer.timeout.connect(self.ticked)
        self.elapsed = QElapsedTimer()
        self.start_frame = 1

    @property
    def running(self) -> bool:
        return self.timer.isActive()

    def start(self, frame: int, fps: float) -> None:
        """Play from ``frame`` (1-based) of a film at ``fps``."""
        self.start_frame = frame
        self.elapsed.start()
        self.timer.start(tick_interval(fps))

    def stop(self) -> None:
        self.timer.stop()

    def retime(self, fps: float) -> None:
        """The film's fps changed while it plays: tick at the new rate."""
        self.timer.setInterval(tick_interval(fps))

    @property
    def seconds(self) -> float:
        """Seconds since it started."""
        return self.elapsed.nsecsElapsed() / 1e9

    def due(self, fps: float, frames: int) -> int:
        """The frame due now (1-based) of a film of ``frames`` frames at ``fps``."""
        return due_frame(self.start_frame, self.seconds, fps, frames)
