"""The Layers panel: the film's animation layers as a list, with a weight slider,
mute, solo, rename, reorder and delete, and the *active layer* a pose edit goes into.

Every change is a command of :mod:`aohm.editor.layer_commands` on the window's undo stack; a
drag of the weight slider is one gesture (one undo step). With a layer active, the window's
pose edits of a frame (rotate, translate, position, menu commands) become keys of that layer
(:meth:`LayersPanel.route`); with "base" active they key the film beneath, as always.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QComboBox,
    QDockWidget,
    QHBoxLayout,
    QInputDialog,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QSlider,
    QVBoxLayout,
    QWidget,
)

from aohm.editor import commands as C
from aohm.editor import layer_commands as L
from aohm.editor.commands import new_gesture
from aohm.interp.layers import past_limits, past_limits_words
from aohm.ui.docks import install_dock

BASE = "(base keys)"
STEPS = 1000  # the slider's steps from weight 0 to 1


class LayersPanel(QDockWidget):
    def __init__(self, window):
        super().__init__("Layers", window)
        self.setObjectName("layersDock")
        self.window = window
        self.session = window.session
        body = QWidget()
        v = QVBoxLayout(body)
        v.setContentsMargins(4, 4, 4, 4)
        self.list = QListWidget()
        self.list.setToolTip("the film's layers, in the order they act over the keys")
        v.addWidget(self.list, 1)
        #: where a layer is stopped at a joint's limits (the frames shown keep the limits; said here, and by aohm check)
        self.limits = QLabel("")
        self.limits.setWordWrap(True)
        self.limits.setStyleSheet("color: #d04030")
        v.addWidget(self.limits)
        row = QHBoxLayout()
        row.addWidget(QLabel("weight"))
        self.slider = QSlider(Qt.Horizontal)
        self.slider.setRange(0, STEPS)
        self.slider.setToolTip("the selected layer's weight, 0 to 1")
        self.weight_label = QLabel("—")
        row.addWidget(self.slider, 1)
        row.addWidget(self.weight_label)
        v.addLayout(row)
        buttons = QHBoxLayout()
        self.buttons = {}
        for name, text, tip in (
            ("mute", "Mute", "switch the layer off or on"),
            ("solo", "Solo", "play only the soloed layers"),
            ("rename", "Rename…", "give the layer another name"),
            ("up", "↑", "act earlier"),
            ("down", "↓", "act later"),
            ("delete", "Delete", "take the layer off (the frames beneath come back)"),
        ):
            b = QPushButton(text)
            b.setToolTip(tip)
            buttons.addWidget(b)
            self.buttons[name] = b
        v.addLayout(buttons)
        active = QHBoxLayout()
        active.addWidget(QLabel("pose edits go into"))
        self.active = QComboBox()
        self.active.setToolTip("the active layer: a pose edit keys it instead of the keys beneath")
        active.addWidget(self.active, 1)
        v.addLayout(active)
        self.setWidget(body)
        self._gesture = None
        self._filling = False

        self.list.currentRowChanged.connect(lambda _: self._show_selected())
        self.slider.sliderPressed.connect(self._drag_begins)
        self.slider.sliderReleased.connect(self._drag_ends)
        self.slider.valueChanged.connect(self._slid)
        self.buttons["mute"].clicked.connect(lambda: self._toggle("mute"))
        self.buttons["solo"].clicked.connect(lambda: self._toggle("solo"))
        self.buttons["rename"].clicked.connect(lambda: self.window._guard(self.rename))
        self.buttons["up"].clicked.connect(lambda: self._move(-1))
        self.buttons["down"].clicked.connect(lambda: self._move(+1))
        self.buttons["delete"].clicked.connect(self._delete)
        window.session.events.film.connect(lambda *_: self.refresh())
        self.refresh()

    # --- what the panel shows -----------------------------------------------------------------------
    @property
    def layers(self):
        return list(self.window.session.film.layers or ())

    def selected(self):
        i = self.list.currentRow()
        layers = self.layers
        return layers[i] if 0 <= i < len(layers) else None

    @property
    def active_layer(self) -> str | None:
        name = self.active.currentText()
        return None if name in ("", BASE) else name

    def refresh(self) -> None:
        """The list and the active choice after any change of the film (undo included)."""
        self.session = self.window.session
        self._filling = True
        try:
            keep, row = self.active_layer, max(self.list.currentRow(), 0)
            layers = self.layers
            texts = []
            for lay in layers:
                state = " muted" if lay.mute else (" solo" if lay.solo else "")
                texts.append(
                    f"{lay.name}   {lay.first}–{lay.last}"
                    + (f" ±{lay.falloff}" if lay.falloff else "")
                    + f"   {lay.blend}   w {lay.weight:.2f}{state}"
                )
            if self.list.count() == len(texts):  # the same layers: the rows change in place
                for i, text in enumerate(texts):  # (a slider drag under way is not disturbed)
                    self.list.item(i).setText(text)
            else:
                self.list.clear()
                for text in texts:
                    self.list.addItem(QListWidgetItem(text))
            names = [lay.name for lay in layers]
            if [self.active.itemText(i) for i in range(self.active.count())] != [BASE, *names]:
                self.active.clear()
                self.active.addItems([BASE, *names])
                self.active.setCurrentText(keep if keep in names else BASE)
            if names and self.list.currentRow() < 0:
                self.list.setCurrentRow(min(row, len(names) - 1))
            if not self.slider.isSliderDown():  # (after a drag, not at each of its steps)
                self._show_limits()
        finally:
            self._filling = False
        self._show_selected()

    def _show_limits(self) -> None:
        rows = past_limits(self.session.film)
        words = [past_limits_words(r) for r in rows[:4]] + ([f"and {len(rows) - 4} more"] if len(rows) > 4 else [])
        self.limits.setText("; ".join(words))
        self.limits.setVisible(bool(rows))

    def _show_selected(self) -> None:
        lay = self.selected()
        for b in self.buttons.values():
            b.setEnabled(lay is not None)
        if not self.slider.isSliderDown():
            self.slider.setEnabled(lay is not None)
        if lay is None:
            self.weight_label.setText("—")
            return
        self._filling = True
        try:
            if not self.slider.isSliderDown():
                self.slider.setValue(round(lay.weight * STEPS))
            self.weight_label.setText(f"{lay.weight:.2f}")
            self.buttons["mute"].setText("Unmute" if lay.mute else "Mute")
            self.buttons["solo"].setText("Unsolo" if lay.solo else "Solo")
        finally:
            self._filling = False

    # --- changes ----------------------------------------------------------------------------------
    def _drag_begins(self) -> None:
        self._gesture = new_gesture("layer weight")

    def _drag_ends(self) -> None:
        self._gesture = None
        self.window._guard(self._show_limits)

    def _slid(self, value: int) -> None:
        lay = self.selected()
        if self._filling or lay is None:
            return
        self.set_weight(lay.name, value / STEPS, self._gesture or new_gesture("layer weight"))

    def set_weight(self, name: str, weight: float, gesture=None):
        return self.window.push(lambda: L.SetLayerWeight(self.window.session, name, weight, gesture), quiet=True)

    def _toggle(self, what: str) -> None:
        lay = self.selected()
        if lay is None:
            return
        s = self.window.session
        if what == "mute":
            self.window.push(lambda: L.MuteLayer(s, lay.name, not lay.mute))
        else:
            self.window.push(lambda: L.SoloLayer(s, lay.name, not lay.solo))

    def rename(self, new: str | None = None):
        lay = self.selected()
        if lay is None:
            return None
        if new is None:
            new, ok = QInputDialog.getText(self, "Rename layer", f"new name of layer {lay.name}:", text=lay.name)
            if not ok:
                return None
        was_active = self.active_layer == lay.name
        cmd = self.window.push(lambda: L.RenameLayer(self.window.session, lay.name, new.strip()))
        if cmd is not None and was_active:  # the active layer stays active under its new name
            self.active.setCurrentText(new.strip())
        return cmd

    def _move(self, by: int) -> None:
        lay, i = self.selected(), self.list.currentRow()
        if lay is None or not 0 <= i + by < len(self.layers):
            return
        if self.window.push(lambda: L.MoveLayer(self.window.session, lay.name, i + by)) is not None:
            self.list.setCurrentRow(i + by)

    def _delete(self) -> None:
        lay = self.selected()
        if lay is not None:
            self.window.push(lambda: L.RemoveLayer(self.window.session, lay.name))

    # --- the active layer ---------------------------------------------------------------------------
    def route(self, command):
        """A pose edit of a frame made while a layer is active becomes a key of that layer."""
        name = self.active_layer
        if name is None or not isinstance(command, C.PoseEdit) or command.frame is None:
            return command
        return L.LayerKeyEdit(self.window.session, command, name)


def install(window) -> LayersPanel:
    dock = install_dock(
        window,
        LayersPanel(window),
        Qt.RightDockWidgetArea,
        Qt.Horizontal,
        320,
        "Layers",
        "Ctrl+Shift+L",
        "the film's animation layers: weight, mute, solo, order, the active layer",
        "Film",
        "layers",
    )
    window.layers_panel = dock
    return dock
