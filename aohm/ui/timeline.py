"""The timeline: every frame of the film, key-frames marked, the current frame; click or drag
to scrub (LOAD-FRAME by pointing), play/stop at the film's fps (ANIMATE, Appendix B)."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QElapsedTimer, QLineF, QPointF, QRectF, QSize, Qt, QTimer, Signal
from PySide6.QtGui import QColor, QPainter, QPen, QPixmap
from PySide6.QtWidgets import QHBoxLayout, QLabel, QSizePolicy, QSpinBox, QToolButton, QWidget

from aohm.editor.session import Session


class FrameStrip(QWidget):
    """Frames as cells along a line; key-frames as diamonds; the current frame highlighted."""

    scrubbed = Signal(int)  # 1-based frame number under the pointer

    def __init__(self, parent=None):
        super().__init__(parent)
        self.frames = 0
        self.keys: set[int] = set()
        self._key_tuple: tuple = ()
        self._strip = None
        self.current: int | None = None
        self.setMinimumHeight(34)
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Fixed)
        self.setMouseTracking(False)
        self.setToolTip("click or drag to go to a frame; ◆ marks key-frames")

    def sizeHint(self) -> QSize:
        return QSize(600, 34)

    def set_state(self, frames: int, keys, current: int | None) -> None:
        """The film's frame count and key-frame numbers, and the current frame."""
        keys = tuple(keys)
        if (frames, keys) != (self.frames, self._key_tuple):
            self._strip = None  # ticks and key marks change only with the film
        self.frames, self._key_tuple, self.keys, self.current = frames, keys, set(keys), current
        self.update()

    def set_current(self, current: int | None) -> None:
        """Only the current frame moved (playback, scrubbing): nothing of the film is read."""
        if current != self.current:
            self.current = current
            self.update()

    def frame_at(self, x: float) -> int | None:
        if self.frames <= 0:
            return None
        w = max(self.width() - 12, 1)
        n = int((x - 6) / w * self.frames) + 1
        return min(max(n, 1), self.frames)

    def x_of(self, number) -> float:
        w = max(self.width() - 12, 1)
        return 6 + (np.asarray(number, float) - 0.5) / max(self.frames, 1) * w

    def resizeEvent(self, e) -> None:
        self._strip = None
        super().resizeEvent(e)

    def _draw_strip(self) -> QPixmap:
        """Ticks and key marks, drawn once per film change (a long capture has thousands)."""
        pm = QPixmap(self.size())
        pm.fill(QColor("#23272e"))
        p = QPainter(pm)
        p.setRenderHint(QPainter.Antialiasing)
        mid = self.height() / 2
        p.setPen(QPen(QColor("#596270"), 1))
        p.drawLine(6, int(mid), self.width() - 6, int(mid))
        cell = (self.width() - 12) / self.frames
        step = max(1, int(6 / max(cell, 1e-9)) + 1)  # thin out ticks of long films
        p.setPen(QPen(QColor("#7d8796"), 1))
        xs = self.x_of(np.arange(1, self.frames + 1, step)).astype(int)
        p.drawLines([QLineF(x, mid - 4, x, mid + 4) for x in np.unique(xs)])
        keys = np.array(sorted(self._key_tuple), float)
        if len(keys):
            if cell >= 4:  # diamonds where there is room, else one mark per pixel column
                r = min(6.0, cell / 2)
                p.setPen(Qt.NoPen)
                p.setBrush(QColor("#f0c040"))
                for x in self.x_of(keys):
                    p.drawPolygon([QPointF(x, mid - r), QPointF(x + r, mid), QPointF(x, mid + r), QPointF(x - r, mid)])
            else:
                p.setPen(QPen(QColor("#f0c040"), 1))
                p.drawLines([QLineF(x, mid - 5, x, mid + 5) for x in np.unique(self.x_of(keys).astype(int))])
        p.end()
        return pm

    def paintEvent(self, _event) -> None:
        p = QPainter(self)
        if self.frames <= 0:
            p.fillRect(self.rect(), QColor("#23272e"))
            p.setPen(QColor("#aaaaaa"))
            p.drawText(self.rect(), Qt.AlignCenter, "the film has no frames")
            return
        if self._strip is None or self._strip.size() != self.size():
            self._strip = self._draw_strip()
        p.drawPixmap(0, 0, self._strip)
        if self.current:
            h = self.height()
            cell = (self.width() - 12) / self.frames
            x = float(self.x_of(self.current))
            half = min(max(cell / 2, 2), 8)
            p.fillRect(QRectF(x - half, 2, 2 * half, h - 4), QColor(80, 160, 255, 90))
            p.setPen(QPen(QColor("#4da3ff"), 2))
            p.drawLine(int(x), 1, int(x), h - 1)

    def mousePressEvent(self, e) -> None:
        if e.button() == Qt.LeftButton:
            self._scrub(e.position().x())

    def mouseMoveEvent(self, e) -> None:
        if e.buttons() & Qt.LeftButton:
            self._scrub(e.position().x())

    def _scrub(self, x: float) -> None:
        n = self.frame_at(x)
        if n is not None and n != self.current:
            self.scrubbed.emit(n)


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
        self.timer = QTimer(self)
        self.timer.timeout.connect(self._tick)
        self.clock = QElapsedTimer()
        self._play_from = 1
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
        self.refresh()

    @property
    def playing(self) -> bool:
        return self.timer.isActive()

    def set_playing(self, on: bool) -> None:
        on = bool(on) and len(self.session.film) > 1
        if on and not self.timer.isActive():
            self._play_from = self.session.current or 1
            self.clock.start()
            self.timer.start(max(1, round(1000.0 / self.session.film.fps)))
        elif not on and self.timer.isActive():
            self.timer.stop()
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
        elapsed = self.clock.elapsed() / 1000.0
        due = (self._play_from - 1 + int(elapsed * self.session.film.fps)) % n + 1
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
            if self._keys_shown is None or not np.array_equal(keys, self._keys_shown):
                self._keys_shown = keys.copy()
                self.strip.set_state(n, np.flatnonzero(keys) + 1, self.session.current)
            else:
                self.strip.set_current(self.session.current)
        else:
            self.strip.set_current(self.session.current)
        self.frame_box.blockSignals(True)
        self.frame_box.setRange(1 if n else 0, max(n, 0))
        self.frame_box.setValue(self.session.current or 0)
        self.frame_box.setEnabled(n > 0)
        self.frame_box.blockSignals(False)
        self.count_label.setText(f"of {n} · {film.fps:g} fps")
        if self.timer.isActive():
            self.timer.setInterval(max(1, round(1000.0 / film.fps)))
            if n < 2:
                self.set_playing(False)
