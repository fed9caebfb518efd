"""The control panel and its three modes (Appendix B): main mode (SET-VIEW, SCALE, FRAME,
FILM, START, QUIT), frame mode (INIT-FRAME, ROTATE, TRANSLATE, MENU-COM, SAVE-FRAME,
LOAD-FRAME, POSITION, INFO, COPY, DELETE, INSERT, RETURN) and film mode (INIT-FILM, ANIMATE,
INTER-POL, SAVE-FILM, LOAD-FILM, LOAD-RASTER, INV-PERS, PERSPECT, RETURN).

Buttons are views of the window's QActions (one function, one action, one tooltip). ROTATE and TRANSLATE are not pop-ups any more but
always-visible sliders and spin boxes for the selected joint.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QSize, Qt, Signal
from PySide6.QtWidgets import (QComboBox, QDoubleSpinBox, QGridLayout, QGroupBox, QLabel, QScrollArea, QSizePolicy,
                               QSlider, QStyle, QStyleOptionToolButton, QStylePainter, QTabWidget, QToolButton,
                               QVBoxLayout, QWidget)

from aohm.editor.commands import new_gesture
from aohm.editor.session import Session, limit_text

DOF_LABELS = ("θ  theta", "φ  phi", "ψ  psi")
SLIDER_STEPS = 10  # slider units per degree
PANEL_WIDTH = 320       # pixels: the control panel's least width
TYPED_RANGE = 100000.0  # what a joint's box accepts as typing (the limits decide what is kept)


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


class JointEditor(QGroupBox):
    """ROTATE: θ, φ, ψ of the selected joint as sliders plus spin boxes, within the joint's ranges."""

    rotate = Signal(int, int, float, object)     # joint, dof, value in degrees, gesture token or None
    joint_chosen = Signal(int)
    gesture_started = Signal()                   # a slider pressed: its key edits settle on release
    gesture_ended = Signal()

    def __init__(self, session: Session, parent=None):
        super().__init__("Rotate joint", parent)
        self.joint_box = QComboBox(toolTip="the joint to rotate (or click a joint on the canvas)")
        self.limits_label = QLabel(wordWrap=True)
        self.limits_label.setStyleSheet("color: #666; font-size: 9pt;")
        self.sliders: list[QSlider] = []
        self.spins: list[QDoubleSpinBox] = []
        self._gesture = [None, None, None]
        grid = QGridLayout(self)
        grid.addWidget(QLabel("joint"), 0, 0)
        grid.addWidget(self.joint_box, 0, 1, 1, 2)
        for k in range(3):
            s = QSlider(Qt.Horizontal)
            sp = QDoubleSpinBox(decimals=2, singleStep=1.0, suffix="°", keyboardTracking=False)
            sp.setMinimumWidth(84)
            s.sliderPressed.connect(lambda k=k: self._start_gesture(k))
            s.sliderReleased.connect(lambda k=k: self._end_gesture(k))
            s.valueChanged.connect(lambda v, k=k: self._slider_moved(k, v))
            sp.valueChanged.connect(lambda v, k=k: self._spin_changed(k, v))
            grid.addWidget(QLabel(DOF_LABELS[k]), k + 1, 0)
            grid.addWidget(s, k + 1, 1)
            grid.addWidget(sp, k + 1, 2)
            self.sliders.append(s)
            self.spins.append(sp)
        grid.addWidget(self.limits_label, 4, 0, 1, 3)
        self.joint_box.currentIndexChanged.connect(self._joint_box_changed)
        self.bind(session)

    def bind(self, session: Session) -> None:
        self.session = session
        session.events.film.connect(self._film_changed)
        session.events.pose.connect(self.sync)
        session.events.selection.connect(self._selection_changed)
        self._film_changed()

    @property
    def joint(self) -> int:
        return max(self.joint_box.currentIndex(), 0)

    def _film_changed(self, *_):
        """A film event comes with every pose edit (a drag sends dozens a second): the joint
        list and the ranges are rebuilt only for another figure, else only the values shown."""
        sk = self.session.skeleton
        if sk is getattr(self, "_configured_skeleton", None):
            return  # the pose event that follows shows the values
        self._configured_skeleton = sk
        names = [f"{n}" if d == n else f"{n} — {d}" for n, d in zip(sk.names, sk.display_names)]
        if [self.joint_box.itemText(i) for i in range(self.joint_box.count())] != names:
            self.joint_box.blockSignals(True)
            self.joint_box.clear()
            self.joint_box.addItems(names)
            self.joint_box.setCurrentIndex(self.session.selected if self.session.selected is not None else 0)
            self.joint_box.blockSignals(False)
        self._configure()

    def _selection_changed(self, j):
        if j is not None and j != self.joint_box.currentIndex():
            self.joint_box.setCurrentIndex(j)

    def _joint_box_changed(self, j):
        if j >= 0:
            self._configure()
            self.joint_chosen.emit(j)

    def _configure(self):
        """Ranges and availability of θ, φ, ψ for the chosen joint (its motion type and limits)."""
        sk = self.session.skeleton
        j = self.joint
        ranges = sk.limits[j].ranges
        defaults = ((0.0, 180.0), (-180.0, 180.0), (-180.0, 180.0))
        for k in range(3):
            lo, hi = defaults[k]
            r = ranges[k]
            if r is not None and not r.periodic:
                lo, hi = r.lo, r.hi
            free = bool(sk.free[j, k])
            for w in (self.sliders[k], self.spins[k]):
                w.blockSignals(True)
                w.setEnabled(free)
            self.sliders[k].setRange(int(np.floor(lo * SLIDER_STEPS)), int(np.ceil(hi * SLIDER_STEPS)))
            # the box takes any number typed: one outside the limits stops at the nearest
            # allowed value with a message (a box clamped to its range turned a typed 160
            # into 16 when the 0 was refused)
            self.spins[k].setRange(-TYPED_RANGE, TYPED_RANGE)
            self.spins[k].setWrapping(False)
            tip = "" if free else f"{sk.names[j]} is a {sk.motion_label(j)} joint: it has no {DOF_LABELS[k][0]}"
            self.sliders[k].setToolTip(tip)
            self.spins[k].setToolTip(tip)
            for w in (self.sliders[k], self.spins[k]):
                w.blockSignals(False)
        self.limits_label.setText(f"{sk.motion_label(j)} · limits: {limit_text(sk, j)}")
        self.sync()

    def sync(self, *_):
        """Show the pose's values (after an edit, an undo, a refusal or a frame change)."""
        state = self.session.pose.angles[self.joint]
        for k in range(3):
            # a held slider is set too: dragged past a limit, its handle stays at the value
            # the figure takes (the boundary), not under the pointer
            self.sliders[k].blockSignals(True)
            self.sliders[k].setValue(int(round(state[k] * SLIDER_STEPS)))
            self.sliders[k].blockSignals(False)
            self.spins[k].blockSignals(True)
            self.spins[k].setValue(float(state[k]))
            self.spins[k].blockSignals(False)

    def _start_gesture(self, k):
        self._gesture[k] = new_gesture("slider")
        self.gesture_started.emit()

    def _end_gesture(self, k):
        self._gesture[k] = None
        self.gesture_ended.emit()
        self.sync()

    def _slider_moved(self, k, v):
        value = v / SLIDER_STEPS
        self.spins[k].blockSignals(True)
        self.spins[k].setValue(value)
        self.spins[k].blockSignals(False)
        self.rotate.emit(self.joint, k, value, self._gesture[k])

    def _spin_changed(self, k, v):
        self.rotate.emit(self.joint, k, float(v), None)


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
        v.addWidget(button_grid(actions, ["view_quad", "view_front", "view_side", "view_top", "view_iso",
                                          "frame_figure", "onion", "perspective"]))
        v.addStretch(1)

        frame = QWidget()
        v = QVBoxLayout(frame)
        v.addWidget(button_grid(actions, ["init_frame", "save_frame", "load_frame", "set_key",
                                          "insert_frame", "copy_frame", "delete_frame", "info",
                                          "key_changed", "key_joint"]))
        v.addWidget(self.joint_editor)
        v.addWidget(self.translate_editor)
        pos = QGroupBox("Position / menu commands")
        pv = QVBoxLayout(pos)
        pv.addWidget(button_grid(actions, ["position", "cursor", "cursor_plane", "do_com", "change_par",
                                           "define_com", "del_com", "walk"]))
        v.addWidget(pos)
        v.addWidget(button_grid(actions, ["undo", "redo", "return"], columns=3))
        v.addStretch(1)

        film = QWidget()
        v = QVBoxLayout(film)
        v.addWidget(button_grid(actions, ["init_film", "animate", "interpolate", "bake", "frame_rate", "save_film",
                                          "save_film_as", "load_film", "import_bvh", "export_bvh", "load_raster",
                                          "export_images", "inv_pers", "perspect", "return"]))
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
