"""The curve editor dock: the channels on the left (every joint's θ φ ψ and the body's x y z,
ticked to draw them; the selected joint's are ticked for you), the plot
(``aohm.ui.curve_view``) and a row of buttons — fit all, frame selected, and the selected
key's tangent type (auto-clamped, linear, flat, free with handles, stepped).

It sits in the window's bottom dock area beside the dope sheet (``aohm.ui.dope_sheet``), as a
tab of one dock strip, and the window grows to hold it when there is room, so the 3-D views
keep their size (``aohm.ui.docks``)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor
from PySide6.QtWidgets import (
    QDockWidget,
    QHBoxLayout,
    QListWidget,
    QListWidgetItem,
    QSplitter,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from aohm.model.gaps import TANGENTS
from aohm.ui.curve_channels import all_channels, colour_of, joint_channels, label_of
from aohm.ui.curve_view import CurveEditor
from aohm.ui.docks import install_dock

#: the tangent buttons' words (the file's words are TANGENTS)
TANGENT_TEXT = {"auto": "Auto-clamped", "linear": "Linear", "flat": "Flat", "free": "Free", "stepped": "Stepped"}
TANGENT_TIPS = {
    "auto": "the spline's own tangent, clamped so the curve never overshoots a key",
    "linear": "the gap after the key is a straight line (thesis eq. 5)",
    "flat": "the curve stops at the key (zero tangent)",
    "free": "the tangent's handles drag its length (the key's tension)",
    "stepped": "hold the key's value until the next key",
}


class ChannelList(QListWidget):
    """Every channel of the figure, ticked to draw it."""

    def __init__(self, editor: CurveEditor, parent=None):
        super().__init__(parent)
        self.editor = editor
        self.setMinimumWidth(120)
        self._auto: set = set()  # ticked because their joint was selected
        self._filling = False
        self.itemChanged.connect(self._ticked)

    def fill(self, skeleton) -> None:
        self._filling = True
        self._first = None
        shown = set(self.editor.shown)
        self.clear()
        self.ids = all_channels(skeleton)
        for cid in self.ids:
            item = QListWidgetItem(label_of(skeleton, cid))
            item.setFlags(item.flags() | Qt.ItemIsUserCheckable)
            item.setCheckState(Qt.Checked if cid in shown else Qt.Unchecked)
            item.setData(Qt.UserRole, cid)
            item.setForeground(QColor.fromHsv(*colour_of(cid)).darker(150))  # the curve's colour
            self.addItem(item)
        self._filling = False
        self._apply()

    def _ticked(self, item) -> None:
        if not self._filling:
            self._auto.discard(item.data(Qt.UserRole))  # the animator's own choice now
            self._apply()

    def _apply(self) -> None:
        ids = [self.item(i).data(Qt.UserRole) for i in range(self.count()) if self.item(i).checkState() == Qt.Checked]
        self.editor.set_channels(ids)

    def show_ids(self, ids, auto: bool = True) -> None:
        """Tick ``ids``; with ``auto`` the channels ticked for the last selection are unticked."""
        self._filling = True
        want = set(ids)
        first = None
        for i in range(self.count()):
            item = self.item(i)
            cid = item.data(Qt.UserRole)
            if cid in want and first is None:
                first = item
            if cid in want and item.checkState() != Qt.Checked:
                item.setCheckState(Qt.Checked)
                if auto:
                    self._auto.add(cid)
            elif auto and cid in self._auto and cid not in want:
                item.setCheckState(Qt.Unchecked)
                self._auto.discard(cid)
        self._filling = False
        if first is not None:
            self._first = first
            self.scrollToItem(first, QListWidget.PositionAtTop)
        self._apply()

    def showEvent(self, e) -> None:
        super().showEvent(e)
        first = getattr(self, "_first", None)
        if first is not None:  # scrolled before the list was laid out: again, now
            self.scrollToItem(first, QListWidget.PositionAtTop)


class CurveDock(QDockWidget):
    def __init__(self, window):
        super().__init__("Curves", window)
        self.setObjectName("curveDock")
        s = window.session
        self.session = s
        self.view = CurveEditor(s, window.push)
        self.channel_list = ChannelList(self.view)
        body = QWidget()
        v = QVBoxLayout(body)
        v.setContentsMargins(2, 2, 2, 2)
        v.setSpacing(2)
        row = QHBoxLayout()
        row.setSpacing(2)
        for text, tip, slot in (
            ("Fit all", "show every frame and value of the ticked channels (Home)", self.view.fit_all),
            ("Frame selected", "zoom to the selected key and its neighbours (F)", self.view.frame_selected),
        ):
            row.addWidget(self._button(text, tip, slot))
        row.addSpacing(12)
        self.tangent_buttons = {}
        for kind in TANGENTS:
            b = self._button(
                TANGENT_TEXT[kind], f"selected key: {TANGENT_TIPS[kind]}", lambda k=kind: self.view.set_tangent(k)
            )
            b.setCheckable(True)
            self.tangent_buttons[kind] = b
            row.addWidget(b)
        row.addStretch(1)
        v.addLayout(row)
        split = QSplitter(Qt.Horizontal)
        split.addWidget(self.channel_list)
        split.addWidget(self.view)
        split.setStretchFactor(1, 1)
        split.setSizes([150, 900])
        v.addWidget(split, 1)
        self.setWidget(body)
        self._skeleton = None
        ev = s.events
        ev.film.connect(lambda *_: self._film_changed())
        ev.selection.connect(lambda j: self._selected(j))
        ev.frame.connect(lambda *_: self._show_tangent())
        self.view.keySelected.connect(lambda *_: self._show_tangent())
        self._film_changed()

    def _button(self, text, tip, slot) -> QToolButton:
        b = QToolButton()
        b.setText(text)
        b.setToolTip(tip)
        b.clicked.connect(lambda *_: slot())
        return b

    def _film_changed(self) -> None:
        sk = self.session.skeleton
        if sk is not self._skeleton:  # another figure: its channels
            self._skeleton = sk
            self.view.selected_key = None
            self.view.view = None
            self.view.shown = [c for c in self.view.shown if c in set(all_channels(sk))]
            self.channel_list.fill(sk)
            if not self.view.shown:
                self.channel_list.show_ids(all_channels(sk)[:3], auto=False)  # the body's x y z
        sel = self.view.selected_key
        if sel and sel[1] >= len(self.session.film):
            self.view.selected_key = None
        self._show_tangent()

    def _selected(self, j) -> None:
        if j is not None:
            self.channel_list.show_ids(joint_channels(self.session.skeleton, j))

    def _show_tangent(self) -> None:
        frame = self.view.tangent_frame()
        now = TANGENTS[int(self.session.film.tangent[frame - 1])] if frame else None
        for kind, b in self.tangent_buttons.items():
            b.setChecked(kind == now)
            b.setEnabled(frame is not None)


def install(window) -> CurveDock:
    dock = install_dock(
        window,
        CurveDock(window),
        Qt.BottomDockWidgetArea,
        Qt.Vertical,
        320,
        "Curves",
        "Ctrl+Shift+G",
        "the curve editor: the ticked channels over the frames, keys, tangents and ease",
        "View",
        "curves",
    )
    window.curve_dock = dock
    return dock
