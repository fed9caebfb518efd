"""The timeline: transport buttons, the frame strip (every frame of the film, key-frames
marked: :mod:`aohm.ui.frame_strip`) and the frame number; play/stop at the film's fps
(ANIMATE, Appendix B) by the playback clock (:mod:`aohm.ui.playback`)."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Signal
from PySide6.QtWidgets import QHBoxLayout, QLabel, QSpinBox, QToolButton, QWidget

from aohm.editor.session import Session
from aohm.ui.frame_strip import FrameStrip
from aohm.ui.playback import PlaybackClock


class Timeline(QWidget):
    """Transport buttons, the frame strip and the frame number; plays at the film's fps."""

    playing_changed = Signal(bool)

    def __init__(self, session: Session, parent=None):
        super().__init__(parent)
        self.strip = FrameStrip()
        self.play_button = QToolButton(text="▶", toolTip="play / stop (Space)")
        self.play_button.setCheckable(True)
        self.first_button = QToolButton(text="|◀◀", toolTip="first frame (Ctrl+Home)")
        self.prev_button = QToolButton(text="◀|", toolTip="previous frame (Alt+Left)")
        self.next_button = QToolButton(text="|▶", toolTip="next frame (Alt+Right)")
        self.last_button = QToolButton(text="▶▶|", toolTip="last frame (Ctrl+End)")
        self.frame_box = QSpinBox(toolTip="frame under consideration")
        self.frame_box.setKeyboardTracking(False)
        self.count_label = QLabel()
        lay = QHBoxLayout(self)
        lay.setContentsMargins(4, 2, 4, 2)
        for w in (self.first_button, self.prev_button, self.play_button, self.next_button, self.last_button):
            lay.addWidget(w)
        lay.addWidget(self.strip, 1)
        lay.addWidget(QLabel("frame"))
        lay.addWidget(self.frame_box)
        lay.addWidget(self.count_label)
        self.clock = PlaybackClock(self)  # plays at the film's fps (aohm.ui.playback)
        self.clock.ticked.connect(self._tick)
        self.strip.scrubbed.connect(self._go)
        self.frame_box.valueChanged.connect(self._go)
        self.play_button.toggled.connect(self.set_playing)
        self.first_button.clicked.connect(lambda: self._go(1))
        self.prev_button.clicked.connect(lambda: self.session.step(-1))
        self.next_button.clicked.connect(lambda: self.session.step(1))
        self.last_button.clicked.connect(lambda: self._go(len(self.session.film)))
        self.on_error = None  # set by the window: shows a message
        self._film_state = None  # (film, revision, frames) the strip shows
        self._keys_shown = None  # the key flags the strip shows
        self.bind(session)

    def bind(self, session: Session) -> None:
        self.session = session
        session.events.film.connect(self.refresh)
        session.events.frame.connect(self.refresh)
        session.events.selection.connect(self._selection_changed)
        self.refresh()

    def _selection_changed(self, *_):
        self._keys_shown = None  # the selected joint's keys are drawn with the film's
        self._film_state = None
        self.refresh()

    def set_flagged(self, frames) -> None:
        """Mark frames (1-based numbers) on the strip, e.g. the ones ``aohm check`` flags."""
        self.strip.set_flagged(frames)

    @property
    def selection(self) -> tuple[int, int] | None:
        """The selected range of frames (first, last), or None."""
        return self.strip.selection

    @property
    def playing(self) -> bool:
        return self.clock.running

    def set_playing(self, on: bool) -> None:
        on = bool(on) and len(self.session.film) > 1
        if on and not self.clock.running:
            self.clock.start(self.session.current or 1, self.session.film.fps)
        elif not on and self.clock.running:
            self.clock.stop()
        if self.play_button.isChecked() != on:
            self.play_button.blockSignals(True)
            self.play_button.setChecked(on)
            self.play_button.blockSignals(False)
        self.play_button.setText("■" if on else "▶")
        self.playing_changed.emit(on)

    def _tick(self) -> None:
        """The frame due now at the film's fps (a slow redraw skips frames instead of slowing the film)."""
        n = len(self.session.film)
        if n < 2:
            self.set_playing(False)
            return
        due = self.clock.due(self.session.film.fps, n)
        if due == self.session.current:
            return
        self._go(due)

    def _go(self, n: int) -> None:
        if not len(self.session.film) or n == self.session.current:
            return
        try:
            self.session.go_to(int(n))
        except Exception as e:  # FrameNumberError from a stale number: say it, do not crash
            if self.on_error:
                self.on_error(str(e))

    def refresh(self, *_):
        """After a film or frame event. The frame strip's film part is read again only when the
        film (or its revision) is new, so playing a long film costs each tick O(1) here."""
        film = self.session.film
        n = len(film)
        state = (id(film), self.session.revision, n)
        if state != self._film_state:
            # a pose edit makes a new revision but seldom new key marks: the strip is redrawn
            # only when the keys differ (a comparison of n booleans, not a redraw of n marks)
            self._film_state = state
            keys = np.asarray(film.keys, bool)
            own = film.joint_keys
            sel = self.session.selected
            shown = (keys, own.any(axis=1), own[:, sel] if sel is not None and sel < own.shape[1] else None)
            if self._keys_shown is None or not all(
                (a is None and b is None) or (a is not None and b is not None and np.array_equal(a, b))
                for a, b in zip(shown, self._keys_shown)
            ):
                self._keys_shown = tuple(None if a is None else a.copy() for a in shown)
                self.strip.set_state(
                    n,
                    np.flatnonzero(keys) + 1,
                    self.session.current,
                    np.flatnonzero(shown[1]) + 1,
                    np.zeros(0, int) if shown[2] is None else np.flatnonzero(shown[2]) + 1,
                )
            else:
                self.strip.set_current(self.session.current)
        else:
            self.strip.set_current(self.session.current)
        # the same range and text again would still ask for a new layout of the timeline on
        # every frame of playback (and a repaint of the window around it)
        box, lowest, value = self.frame_box, 1 if n else 0, self.session.current or 0
        box.blockSignals(True)
        if (box.minimum(), box.maximum()) != (lowest, max(n, 0)):
            box.setRange(lowest, max(n, 0))
        if box.value() != value:
            box.setValue(value)
        if box.isEnabled() != (n > 0):
            box.setEnabled(n > 0)
        box.blockSignals(False)
        count = f"of {n} · {film.fps:g} fps"
        if self.count_label.text() != count:
            self.count_label.setText(count)
        if self.clock.running:
            self.clock.retime(film.fps)
            if n < 2:
                self.set_playing(False)
