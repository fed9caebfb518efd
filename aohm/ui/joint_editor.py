"""ROTATE (Appendix B, Fig. B.6) as always-visible sliders and boxes for the selected joint.

The joint reads in anatomical terms (flexion, abduction, rotation, ...: aohm.model.anatomy,
docs/design.md section 3), zero at rest, each slider spanning the values the joint's limits
allow on that axis with its other axes held, and the allowed interval written under it. "θ φ ψ"
switches to the thesis's own parameters, as the files keep them (and a joint without an
anatomical reading, a capture's, always shows them). A value typed outside the limits stops at
the boundary, with the message the sliders give.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtWidgets import QCheckBox, QComboBox, QDoubleSpinBox, QGridLayout, QGroupBox, QLabel, QSlider

from aohm.editor.anatomical_edit import all_allowed_intervals, interval_around
from aohm.editor.commands import new_gesture
from aohm.editor.session import Session, limit_text
from aohm.model.anatomy import anatomical, convention, wrap_degrees

DOF_LABELS = ("θ  theta", "φ  phi", "ψ  psi")
SLIDER_STEPS = 10  # slider units per degree
TYPED_RANGE = 100000.0  # what a joint's box accepts as typing (the limits decide what is kept)
SPAN_DELAY_MS = 60  # the anatomical sliders' spans follow the pose once the edits pause this long


def _deg(x: float) -> str:
    return f"{round(float(x), 1) + 0.0:g}°"


class JointEditor(QGroupBox):
    """The selected joint's anatomical axes (or θ, φ, ψ) as sliders plus spin boxes."""

    #: joint, axis (an anatomical word such as "flexion", or 0 1 2 for θ φ ψ), degrees, gesture token or None
    rotate = Signal(int, object, float, object)
    joint_chosen = Signal(int)
    gesture_started = Signal()  # a slider pressed: its key edits settle on release
    gesture_ended = Signal()

    def __init__(self, session: Session, parent=None):
        super().__init__("Rotate joint", parent)
        self.joint_box = QComboBox(toolTip="the joint to rotate (or click a joint on the canvas)")
        self.thesis_box = QCheckBox(
            "θ φ ψ",
            toolTip="edit the thesis's joint parameters θ, φ, ψ (as the files "
            "keep them) instead of the anatomical values",
        )
        self.limits_label = QLabel(wordWrap=True)
        self.limits_label.setStyleSheet("color: #666; font-size: 9pt;")
        self.names: list[QLabel] = []
        self.sliders: list[QSlider] = []
        self.spins: list[QDoubleSpinBox] = []
        self.ranges: list[QLabel] = []  # the allowed interval under each slider
        self.axes: tuple = (0, 1, 2)  # what each row edits: anatomical words, or θ φ ψ as 0 1 2
        self._gesture = [None, None, None]
        grid = QGridLayout(self)
        grid.setVerticalSpacing(1)
        grid.addWidget(QLabel("joint"), 0, 0)
        grid.addWidget(self.joint_box, 0, 1)
        grid.addWidget(self.thesis_box, 0, 2)
        for k in range(3):
            name = QLabel(DOF_LABELS[k])
            s = QSlider(Qt.Horizontal)
            sp = QDoubleSpinBox(decimals=2, singleStep=1.0, suffix="°", keyboardTracking=False)
            sp.setMinimumWidth(84)
            rng = QLabel()
            rng.setStyleSheet("color: #666; font-size: 8pt;")
            s.sliderPressed.connect(lambda k=k: self._start_gesture(k))
            s.sliderReleased.connect(lambda k=k: self._end_gesture(k))
            s.valueChanged.connect(lambda v, k=k: self._slider_moved(k, v))
            sp.valueChanged.connect(lambda v, k=k: self._spin_changed(k, v))
            grid.addWidget(name, 2 * k + 1, 0)
            grid.addWidget(s, 2 * k + 1, 1)
            grid.addWidget(sp, 2 * k + 1, 2)
            grid.addWidget(rng, 2 * k + 2, 1, 1, 2)
            self.names.append(name)
            self.sliders.append(s)
            self.spins.append(sp)
            self.ranges.append(rng)
        grid.addWidget(self.limits_label, 7, 0, 1, 3)
        self._span_timer = QTimer(self, singleShot=True, interval=SPAN_DELAY_MS, timeout=self.update_spans)
        self._spans_of = None  # the joint and state the spans shown were found for
        self.joint_box.currentIndexChanged.connect(self._joint_box_changed)
        self.thesis_box.toggled.connect(lambda _on: self._configure())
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

    @property
    def anatomical(self) -> bool:
        """Do the rows edit anatomical values (else θ, φ, ψ)?"""
        return isinstance(self.axes[0], str)

    def set_thesis_terms(self, on: bool) -> None:
        """θ φ ψ (True) or the anatomical values (False) in the rows."""
        self.thesis_box.setChecked(on)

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
        """The rows for the chosen joint: its anatomical axes, or θ, φ, ψ with its ranges."""
        sk = self.session.skeleton
        j = self.joint
        conv = None if self.thesis_box.isChecked() else convention(sk, j)
        self.axes = conv.words if conv is not None else (0, 1, 2)
        for k in range(3):
            used = k < len(self.axes)
            for w in (self.names[k], self.sliders[k], self.spins[k], self.ranges[k]):
                w.blockSignals(True)
                w.setVisible(used)
            if conv is not None and used:
                axis = conv.shown[k]
                self.names[k].setText(axis.word)
                tip = f"{sk.names[j]} {axis.label} (0 at rest)"
                free = True
            else:
                self.names[k].setText(DOF_LABELS[k])
                free = bool(sk.free[j, k])
                tip = "" if free else f"{sk.names[j]} is a {sk.motion_label(j)} joint: it has no {DOF_LABELS[k][0]}"
            for w in (self.names[k], self.sliders[k], self.spins[k]):
                w.setToolTip(tip)
            self.sliders[k].setEnabled(free)
            self.spins[k].setEnabled(free)
            # the box takes any number typed: one outside the limits stops at the nearest
            # allowed value with a message (a box clamped to its range turned a typed 160
            # into 16 when the 0 was refused)
            self.spins[k].setRange(-TYPED_RANGE, TYPED_RANGE)
            self.spins[k].setWrapping(False)
            if conv is None:
                self._thesis_range(k)
            for w in (self.names[k], self.sliders[k], self.spins[k], self.ranges[k]):
                w.blockSignals(False)
        self.sync()
        self.update_spans()  # another joint: its spans at once

    def _thesis_range(self, k: int) -> None:
        sk, j = self.session.skeleton, self.joint
        lo, hi = ((0.0, 180.0), (-180.0, 180.0), (-180.0, 180.0))[k]
        r = sk.limits[j].ranges[k]
        if r is not None and not r.periodic:
            lo, hi = r.lo, r.hi
        self.sliders[k].setRange(int(np.floor(lo * SLIDER_STEPS)), int(np.ceil(hi * SLIDER_STEPS)))
        self.ranges[k].setText(f"range {_deg(lo)} to {_deg(hi)}" if r is not None else "")

    def values(self) -> np.ndarray:
        """What the rows show for the pose: the anatomical values, or θ, φ, ψ."""
        state = self.session.pose.angles[self.joint]
        if self.anatomical:
            return wrap_degrees(anatomical(self.session.skeleton, self.joint, state))
        return np.asarray(state, float)

    def sync(self, *_):
        """Show the pose's values (after an edit, an undo, a refusal or a frame change); the
        anatomical rows' spans follow a moment later (:meth:`update_spans`)."""
        sk, j = self.session.skeleton, self.joint
        state = self.session.pose.angles[j]
        values = self.values()
        for k in range(len(self.axes)):
            slider = self.sliders[k]
            slider.blockSignals(True)
            # a held slider is set too: dragged past a limit, its handle stays at the value
            # the figure takes (the boundary), not under the pointer
            slider.setValue(int(round(values[k] * SLIDER_STEPS)))
            slider.blockSignals(False)
            self.spins[k].blockSignals(True)
            self.spins[k].setValue(float(values[k]))
            self.spins[k].blockSignals(False)
        thesis = ", ".join(f"{x:.4g}" for x in state)
        self.limits_label.setText(f"{sk.motion_label(j)} · θ φ ψ {thesis} (as filed) · limits: {limit_text(sk, j)}")
        if self.anatomical and self._spans_of != self._span_key():
            # the search for the spans takes a few milliseconds: it waits until the edits pause
            # (a slider stepped by its arrow keys paints each step first), and a drag's own span
            # waits for the release, so it never moves under the pointer; a pose event that
            # leaves this joint as it was (another joint's edit, a frame step) needs none
            self._span_timer.start()

    def _span_key(self):
        return (id(self.session.skeleton), self.joint, self.session.pose.angles[self.joint].tobytes())

    def update_spans(self) -> None:
        """Each anatomical slider's span: the allowed interval that holds its value with the
        joint's other axes where they are, all the intervals written under it."""
        if not self.anatomical or any(s.isSliderDown() for s in self.sliders):
            return
        sk, j = self.session.skeleton, self.joint
        spans = all_allowed_intervals(sk, j, self.session.pose.angles[j])
        self._spans_of = self._span_key()
        values = self.values()
        for k, word in enumerate(self.axes):
            ivs = spans[word]
            span = interval_around(ivs, float(values[k]))
            slider = self.sliders[k]
            slider.blockSignals(True)
            if span is not None:
                slider.setRange(
                    int(np.ceil(span[0] * SLIDER_STEPS - 1e-6)), int(np.floor(span[1] * SLIDER_STEPS + 1e-6))
                )
            slider.setValue(int(round(values[k] * SLIDER_STEPS)))
            slider.blockSignals(False)
            self.ranges[k].setText(
                "allowed " + ", ".join(f"{_deg(a)} to {_deg(b)}" for a, b in ivs) if ivs else "no value allowed here"
            )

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
        self.rotate.emit(self.joint, self.axes[k], value, self._gesture[k])

    def _spin_changed(self, k, v):
        self.rotate.emit(self.joint, self.axes[k], float(v), None)
