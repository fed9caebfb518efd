"""View → Reach envelope: one toggle per limb (each wrist and ankle of the figure) that shows
the set of points its end joint can reach with the rest of the body as posed
(``aohm.kinematics.envelope``, drawn by ``aohm.render.envelopes``)."""

from __future__ import annotations

from PySide6.QtCore import QObject, Qt, QTimer
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QApplication

from aohm.errors import AohmError
from aohm.kinematics.envelope import envelope_of
from aohm.kinematics.limb import limb_of


def limb_ends(skeleton) -> list[str]:
    """The figure's joints that end a two-segment limb (wrists and ankles)."""
    return [n for n in skeleton.names if limb_of(skeleton, n) is not None]


class EnvelopeToggles(QObject):
    def __init__(self, window):
        super().__init__(window)
        self.window = window
        self.menu = None
        for a in window.menuBar().actions():
            if a.text().replace("&", "") == "View":
                self.menu = a.menu().addMenu("Reach envelope")
        if self.menu is None:
            self.menu = window.menuBar().addMenu("Reach envelope")
        self._skeleton = None
        self.shown: set[str] = set()
        # after every other view has heard of the film (the canvas makes a new scene for a new
        # figure when it hears it, and the envelopes shown must be set on that one)
        window.session.events.film.connect(lambda *_: QTimer.singleShot(0, self._follow_figure))
        self._follow_figure()

    def _follow_figure(self) -> None:
        """A new figure: its own limbs in the menu; envelopes of limbs it has stay shown."""
        sk = self.window.session.skeleton
        if sk is not self._skeleton:
            self._skeleton = sk
            self.menu.clear()
            for name in list(self.window.actions):
                if name.startswith("envelope_"):
                    del self.window.actions[name]
            ends = limb_ends(sk)
            self.shown &= set(ends)
            for n in ends:
                a = QAction(sk.display_names[sk.index[n]] if n in sk.index else n, self.menu)
                a.setCheckable(True)
                a.setChecked(n in self.shown)
                a.setToolTip(f"show the points {n} can reach with the rest of the body fixed, in its limits")
                a.toggled.connect(lambda on, name=n: self.window._guard(self.set_shown, name, on))
                self.menu.addAction(a)
                self.window.actions[f"envelope_{n}"] = a
            self.menu.setEnabled(bool(ends))
        self._apply()

    def set_shown(self, joint: str, on: bool) -> None:
        sk = self.window.session.skeleton
        if on:
            QApplication.setOverrideCursor(Qt.WaitCursor)
            try:
                env = envelope_of(sk, joint)  # computed once per figure and limb (under a second)
            except AohmError:
                self.window.actions[f"envelope_{joint}"].setChecked(False)
                raise
            finally:
                QApplication.restoreOverrideCursor()
            self.shown.add(joint)
            m = env.margin(sk, self.window.session.pose)
            where = "inside" if m >= 0 else "outside"
            self.window.say(
                f"{joint} reach envelope: {env.volume / 1000:.1f} litres; {joint} is {abs(m):.1f} cm "
                f"{where} its boundary"
            )
        else:
            self.shown.discard(joint)
        self._apply()

    def _apply(self) -> None:
        canvas = self.window.canvas
        if canvas.scene.envelopes != self.shown:  # every film event comes here: redraw only on a change
            canvas.scene.envelopes = set(self.shown)
            canvas.update()


def install(window) -> EnvelopeToggles:
    window.envelope_toggles = EnvelopeToggles(window)
    return window.envelope_toggles
