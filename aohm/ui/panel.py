"""The control panel and its three modes (Appendix B): main mode (SET-VIEW, SCALE, FRAME,
FILM, START, QUIT), frame mode (INIT-FRAME, ROTATE, TRANSLATE, MENU-COM, SAVE-FRAME,
LOAD-FRAME, POSITION, INFO, COPY, DELETE, INSERT, RETURN) and film mode (INIT-FILM, ANIMATE,
INTER-POL, SAVE-FILM, LOAD-FILM, LOAD-RASTER, INV-PERS, PERSPECT, RETURN).

Buttons are views of the window's QActions (one function, one action, one tooltip). ROTATE and TRANSLATE are not pop-ups any more but
always-visible sliders and spin boxes for the selected joint (ROTATE: aohm.ui.joint_editor).
"""

from __future__ import annotations

from PySide6.QtCore import QSize, Qt, Signal
from PySide6.QtWidgets import (
    QDoubleSpinBox,
    QGridLayout,
    QGroupBox,
    QLabel,
    QScrollArea,
    QSizePolicy,
    QStyle,
    QStyleOptionToolButton,
    QStylePainter,
    QTabWidget,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from aohm.editor.session import Session
from aohm.ui.joint_editor import JointEditor

PANEL_WIDTH = 320  # pixels: the control panel's least width


class ActionButton(QToolButton):
    """An action's button whose text never widens the panel: the Undo button's label grows
    with what it undoes ("Undo position RWRIST at (-97.45, 169.2, 7.167)"), so the text is
    elided to the button's width and is whole in the tooltip; the size hint does not follow it."""

    HINT_CHARS = 14

    def sizeHint(self) -> QSize:
        h = super().sizeHint()
        return QSize(min(h.width(), self.fontMetrics().horizontalAdvance("M" * self.HINT_CHARS)), h.height())

    def minimumSizeHint(self) -> QSize:
        h = super().minimumSizeHint()
        return QSize(min(h.width(), self.fontMetrics().horizontalAdvance("M" * 4)), h.height())

    def paintEvent(self, _event) -> None:
        opt = QStyleOptionToolButton()
        self.initStyleOption(opt)
        room = max(self.width() - 12, 8)
        opt.text = self.fontMetrics().elidedText(opt.text, Qt.ElideRight, room)
        QStylePainter(self).drawComplexControl(QStyle.CC_ToolButton, opt)


def action_button(action) -> QToolButton:
    b = ActionButton()
    b.setDefaultAction(action)
    b.setToolButtonStyle(Qt.ToolButtonTextOnly)
    b.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Fixed)
    return b


def button_grid(actions, names, columns: int = 2) -> QWidget:
    w = QWidget()
    g = QGridLayout(w)
    g.setContentsMargins(0, 0, 0, 0)
    g.setSpacing(3)
    for i, name in enumerate(names):
        g.addWidget(action_button(actions[name]), i // columns, i % columns)
    return w


class TranslateEditor(QGroupBox):
    """TRANSLATE (Fig. B.7): the body's position X, Y, Z in cm."""

    translate = Signal(object)  # (x, y, z)

    def __init__(self, session: Session, parent=None):
        super().__init__("Translate body (cm)", parent)
        self.spins = []
        grid = QGridLayout(self)
        for k, axis in enumerate("XYZ"):
            sp = QDoubleSpinBox(decimals=2, minimum=-100000, maximum=100000, singleStep=1.0, keyboardTracking=False)
            sp.valueChanged.connect(self._changed)
            grid.addWidget(QLabel(axis), 0, 2 * k)
            grid.addWidget(sp, 0, 2 * k + 1)
            self.spins.append(sp)
        self.bind(session)

    def bind(self, session: Session) -> None:
        self.session = session
        session.events.pose.connect(self.sync)
        self.sync()

    def sync(self, *_):
        for k, sp in enumerate(self.spins):
            sp.blockSignals(True)
            sp.setValue(float(self.session.pose.root[k]))
            sp.blockSignals(False)

    def _changed(self, *_):
        self.translate.emit(tuple(sp.value() for sp in self.spins))


class ControlPanel(QTabWidget):
    """The three modes as tabs; FRAME / FILM / RETURN switch between them as in the thesis."""

    MAIN, FRAME, FILM = 0, 1, 2

    def __init__(self, session: Session, actions: dict, parent=None):
        super().__init__(parent)
        self.actions = actions
        self.joint_editor = JointEditor(session)
        self.translate_editor = TranslateEditor(session)

        main = QWidget()
        v = QVBoxLayout(main)
        v.addWidget(QLabel("<b>Main mode</b>"))
        v.addWidget(button_grid(actions, ["set_view", "scale", "frame_mode", "film_mode", "start", "quit"]))
        v.addWidget(QLabel("<b>View</b>"))
        v.addWidget(
            button_grid(
                actions,
                [
                    "view_quad",
                    "view_front",
                    "view_side",
                    "view_top",
                    "view_iso",
                    "frame_figure",
                    "onion",
                    "perspective",
                ],
            )
        )
        v.addStretch(1)

        frame = QWidget()
        v = QVBoxLayout(frame)
        v.addWidget(
            button_grid(
                actions,
                [
                    "init_frame",
                    "save_frame",
                    "load_frame",
                    "set_key",
                    "insert_frame",
                    "copy_frame",
                    "delete_frame",
                    "info",
                    "key_changed",
                    "key_joint",
                ],
            )
        )
        v.addWidget(self.joint_editor)
        v.addWidget(self.translate_editor)
        pos = QGroupBox("Position / menu commands")
        pv = QVBoxLayout(pos)
        pv.addWidget(
            button_grid(
                actions, ["position", "cursor", "cursor_plane", "do_com", "change_par", "define_com", "del_com", "walk"]
            )
        )
        v.addWidget(pos)
        v.addWidget(button_grid(actions, ["undo", "redo", "return"], columns=3))
        v.addStretch(1)

        film = QWidget()
        v = QVBoxLayout(film)
        v.addWidget(
            button_grid(
                actions,
                [
                    "init_film",
                    "animate",
                    "interpolate",
                    "bake",
                    "frame_rate",
                    "save_film",
                    "save_film_as",
                    "load_film",
                    "import_bvh",
                    "export_bvh",
                    "load_raster",
                    "export_images",
                    "inv_pers",
                    "perspect",
                    "return",
                ],
            )
        )
        v.addStretch(1)

        for w, title in ((main, "Main"), (frame, "Frame"), (film, "Film")):
            scroll = QScrollArea()
            scroll.setWidget(w)
            scroll.setWidgetResizable(True)
            scroll.setFrameShape(QScrollArea.NoFrame)
            scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)
            self.addTab(scroll, title)
        self.setCurrentIndex(self.FRAME)
        # wide enough for every control side by side with the scroll bar beside them (the
        # panel scrolls only up and down); what it holds never widens it (the buttons elide,
        # the limits wrap), so the views keep the rest of the window
        bar = self.style().pixelMetric(QStyle.PM_ScrollBarExtent)
        content = max(self.widget(i).widget().minimumSizeHint().width() for i in range(self.count()))
        self.setMinimumWidth(max(PANEL_WIDTH, content + bar + 12))

    def set_mode(self, mode: int) -> None:
        self.setCurrentIndex(mode)
