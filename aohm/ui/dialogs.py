"""Pop-up windows of Appendix B: frame numbers for LOAD/COPY/INSERT/DELETE, SCALE (Fig. B.4),
INTER-POL, WALK, the joint-parameter information window (INFO → JOINT-PARAMETERS, Figs.
B.13–B.14) and the confirmations. Each prompt is a function returning the answer or None
(cancelled), so tests can replace it."""

from __future__ import annotations

from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QImage, QPixmap
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QInputDialog,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QMessageBox,
    QPushButton,
    QSpinBox,
    QVBoxLayout,
)

from aohm.interp import DEFAULT_MODE
from aohm.ui.autosave import settings

FILM_FILTER = "AOHM films (*.film);;Figures (*.file);;BVH motion capture (*.bvh);;All files (*)"
RASTER_FILTER = "Pictures and video (*.png *.gif *.mp4);;All files (*)"


def ask_int(parent, title: str, label: str, value: int, lo: int, hi: int) -> int | None:
    v, ok = QInputDialog.getInt(parent, title, label, value, lo, hi)
    return int(v) if ok else None


def ask_float(parent, title: str, label: str, value: float, lo: float, hi: float, decimals: int = 1) -> float | None:
    v, ok = QInputDialog.getDouble(parent, title, label, value, lo, hi, decimals)
    return float(v) if ok else None


def ask_item(parent, title: str, label: str, items: list[str]) -> str | None:
    if not items:
        return None
    v, ok = QInputDialog.getItem(parent, title, label, items, 0, False)
    return v if ok else None


def first_sentence(text: str) -> str:
    """The first sentence of a description (the rest is in the pane below the list)."""
    text = " ".join(str(text).split())
    end = text.find(". ")
    return text if end < 0 else text[: end + 1]


def ask_command(parent, title: str, label: str, commands: list[tuple[str, str]]) -> str | None:
    """DO-COM: a menu command chosen from a list that says what each does — its name and the
    first sentence of its description on each row, the whole description under the list (a
    list of bare names left the animator guessing what STEP-RIGHT or CROUCH would do)."""
    if not commands:
        return None
    dlg = QDialog(parent)
    dlg.setWindowTitle(title)
    dlg.resize(560, 420)
    rows = QListWidget()
    for name, text in commands:
        item = QListWidgetItem(f"{name} — {first_sentence(text)}" if text else name)
        item.setData(Qt.UserRole, name)
        item.setToolTip(text)
        rows.addItem(item)
    about = QLabel(wordWrap=True)
    about.setTextInteractionFlags(Qt.TextSelectableByMouse)
    about.setMinimumHeight(3 * about.fontMetrics().height())
    rows.currentRowChanged.connect(lambda i: about.setText(commands[i][1] if 0 <= i < len(commands) else ""))
    rows.setCurrentRow(0)
    rows.itemDoubleClicked.connect(lambda *_: dlg.accept())
    buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel)
    buttons.accepted.connect(dlg.accept)
    buttons.rejected.connect(dlg.reject)
    lay = QVBoxLayout(dlg)
    lay.addWidget(QLabel(label))
    lay.addWidget(rows, 1)
    lay.addWidget(about)
    lay.addWidget(buttons)
    if dlg.exec() != QDialog.Accepted or rows.currentItem() is None:
        return None
    return rows.currentItem().data(Qt.UserRole)


def ask_text(parent, title: str, label: str, text: str = "") -> str | None:
    v, ok = QInputDialog.getText(parent, title, label, text=text)
    return v.strip() if ok and v.strip() else None


def _form(parent, title: str, rows):
    dlg = QDialog(parent)
    dlg.setWindowTitle(title)
    form = QFormLayout(dlg)
    for label, w in rows:
        form.addRow(label, w)
    buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel)
    buttons.accepted.connect(dlg.accept)
    buttons.rejected.connect(dlg.reject)
    form.addRow(buttons)
    return dlg


def ask_two_frames(
    parent, title: str, first_label: str, second_label: str, first: int, second: int, lo: int, hi1: int, hi2: int
) -> tuple[int, int] | None:
    """COPY (source → destination) and DELETE (first → last)."""
    a, b = QSpinBox(minimum=lo, maximum=hi1, value=first), QSpinBox(minimum=lo, maximum=hi2, value=second)
    dlg = _form(parent, title, [(first_label, a), (second_label, b)])
    return (a.value(), b.value()) if dlg.exec() == QDialog.Accepted else None


#: QSettings keys of INTER-POL's last answer (the dialog opens with it)
INTERPOLATION_KEYS = ("interpolate/inbetweens", "interpolate/keep_spacing", "interpolate/mode")


def ask_interpolation(parent, modes: list[str]) -> tuple[int | None, str] | None:
    """INTER-POL: how many inbetweens between consecutive key-frames (None: keep the present
    spacing of the keys), and how. It opens with the last answer given (kept in the settings,
    so across runs too): it opened at 4 every time, and the animator typed the count again."""
    store = settings()
    count_key, keep_key, mode_key = INTERPOLATION_KEYS
    try:
        last = min(max(int(store.value(count_key, 4)), 0), 1000)
    except (TypeError, ValueError):
        last = 4
    n = QSpinBox(minimum=0, maximum=1000, value=last)
    keep = QCheckBox("keep the present number of frames between keys")
    keep.toggled.connect(lambda on: n.setEnabled(not on))
    keep.setChecked(str(store.value(keep_key, "false")).lower() == "true")
    mode = QComboBox()
    mode.addItems(modes)
    last_mode = str(store.value(mode_key, DEFAULT_MODE))
    mode.setCurrentText(last_mode if last_mode in modes else DEFAULT_MODE)
    dlg = _form(parent, "Interpolate", [("inbetweens between key-frames", n), ("", keep), ("mode", mode)])
    if dlg.exec() != QDialog.Accepted:
        return None
    store.setValue(count_key, n.value())
    store.setValue(keep_key, "true" if keep.isChecked() else "false")
    store.setValue(mode_key, mode.currentText())
    return (None if keep.isChecked() else n.value()), mode.currentText()


def show_text(parent, title: str, html: str) -> None:
    box = QMessageBox(QMessageBox.NoIcon, title, html, QMessageBox.Ok, parent)
    box.setTextFormat(Qt.RichText)
    box.exec()


def ask_walk(parent) -> dict | None:
    """WALK: the goal-directed command's parameters."""
    steps = QSpinBox(minimum=1, maximum=100, value=4)
    length = QDoubleSpinBox(minimum=5, maximum=150, value=60, suffix=" cm")
    height = QDoubleSpinBox(minimum=0, maximum=60, value=10, suffix=" cm")
    cadence = QDoubleSpinBox(minimum=20, maximum=200, value=100, suffix=" steps/min")
    dlg = _form(
        parent, "Walk", [("steps", steps), ("step length", length), ("step height", height), ("cadence", cadence)]
    )
    if dlg.exec() != QDialog.Accepted:
        return None
    return {
        "steps": steps.value(),
        "step_length": length.value(),
        "step_height": height.value(),
        "cadence": cadence.value(),
    }


def ask_destination(parent, title: str, what: str, can_join: bool = True, why_not: str = "") -> str | None:
    """Where WALK's or an import's frames go: 'new' | 'append' | 'insert', None to cancel."""
    box = QMessageBox(QMessageBox.Question, title, f"Where do {what} go?", QMessageBox.Cancel, parent)
    new = box.addButton("A new film", QMessageBox.AcceptRole)
    new.setToolTip("replace the film on the bench (undo brings it back)")
    append = box.addButton("After the last frame", QMessageBox.AcceptRole)
    insert = box.addButton("At the current frame", QMessageBox.AcceptRole)
    for b in (append, insert):
        b.setEnabled(can_join)
        if not can_join:
            b.setToolTip(why_not)
    if not can_join and why_not:
        box.setInformativeText(why_not)
    box.setDefaultButton(new)
    box.exec()
    return {new: "new", append: "append", insert: "insert"}.get(box.clickedButton())


def ask_figure(parent, this_figure: str) -> str | None:
    """INIT-FILM on a film of another figure: 'this' (the film's own figure) | 'default' (the
    default figure), None to cancel."""
    box = QMessageBox(QMessageBox.Question, "INIT-FILM", "Which figure is the new film on?", QMessageBox.Cancel, parent)
    default = box.addButton("The default figure", QMessageBox.AcceptRole)
    this = box.addButton(this_figure[:1].upper() + this_figure[1:], QMessageBox.AcceptRole)
    box.setInformativeText("It starts in the initial orientation, standing at the origin.")
    box.setDefaultButton(default)
    box.exec()
    return {default: "default", this: "this"}.get(box.clickedButton())


def ask_units(parent, name: str, why: str, guess: str, units: list[str]) -> str | None:
    """The unit a capture is in ('cm', 'm', 'in'), the guess from its height the default; None
    to cancel the import."""
    words = {"cm": "Centimetres", "m": "Metres", "in": "Inches"}
    box = QMessageBox(QMessageBox.Question, "Import BVH", f"Which unit is {name} in?", QMessageBox.Cancel, parent)
    box.setInformativeText(f"BVH files do not say. Its {why}; the program works in centimetres.")
    buttons = {
        box.addButton(words.get(u, u) + (" (from its height)" if u == guess else ""), QMessageBox.AcceptRole): u
        for u in units
    }
    box.setDefaultButton(next(b for b, u in buttons.items() if u == guess))
    box.exec()
    return buttons.get(box.clickedButton())


def ask_open_path(parent, title: str = "Load film", filter: str = FILM_FILTER, directory: str = "") -> str | None:
    path, _ = QFileDialog.getOpenFileName(parent, title, directory, filter)
    return path or None


def ask_save_path(
    parent, title: str = "Save film", filter: str = "AOHM films (*.film)", directory: str = "", suffix: str = ".film"
) -> str | None:
    path, _ = QFileDialog.getSaveFileName(parent, title, directory, filter)
    if not path:
        return None
    if suffix and not path.lower().endswith(suffix):
        path += suffix
    return path


def confirm(parent, title: str, text: str) -> bool:
    return QMessageBox.question(parent, title, text) == QMessageBox.Yes


def ask_save_changes(parent, name: str) -> str:
    """'save' | 'discard' | 'cancel' for a film with unsaved changes."""
    box = QMessageBox(
        QMessageBox.Warning,
        "Unsaved changes",
        f"The film {name} has unsaved changes.",
        QMessageBox.Save | QMessageBox.Discard | QMessageBox.Cancel,
        parent,
    )
    box.setInformativeText("Save them before closing it?")
    r = box.exec()
    return {QMessageBox.Save: "save", QMessageBox.Discard: "discard"}.get(r, "cancel")


class JointInfoDialog(QDialog):
    """INFO → JOINT-PARAMETERS: a joint's coordinates and degrees of freedom; 'Parameters' cycles
    All / XYZ-Cor / PhTh-Ang as in Fig. B.13."""

    SHOW = ("All", "XYZ-Cor", "PhTh-Ang")

    def __init__(self, session, parent=None):
        super().__init__(parent)
        self.session = session
        self.setWindowTitle("Joint parameters")
        self.joint_box = QComboBox()
        self.joint_box.addItems(list(session.skeleton.names))
        if session.selected is not None:
            self.joint_box.setCurrentIndex(session.selected)
        self.show_button = QPushButton(f"Parameters: {self.SHOW[0]}")
        self.mode = 0
        self.text = QLabel()
        self.text.setTextInteractionFlags(
            self.text.textInteractionFlags() | self.text.textInteractionFlags().TextSelectableByMouse
        )
        done = QPushButton("Done")
        lay = QVBoxLayout(self)
        lay.addWidget(self.joint_box)
        lay.addWidget(self.show_button)
        lay.addWidget(self.text)
        lay.addWidget(done)
        done.clicked.connect(self.accept)
        self.show_button.clicked.connect(self._cycle)
        self.joint_box.currentIndexChanged.connect(self.refresh)
        session.events.pose.connect(self.refresh)
        session.events.film.connect(self._film_changed)  # another film may be on another figure
        self.finished.connect(self._disconnect)
        self.refresh()

    def _disconnect(self, *_):
        self.session.events.pose.disconnect(self.refresh)
        self.session.events.film.disconnect(self._film_changed)

    def _film_changed(self, *_):
        names = list(self.session.skeleton.names)
        if [self.joint_box.itemText(i) for i in range(self.joint_box.count())] != names:
            old = self.joint_box.currentText()
            self.joint_box.blockSignals(True)
            self.joint_box.clear()
            self.joint_box.addItems(names)
            self.joint_box.setCurrentIndex(names.index(old) if old in names else 0)
            self.joint_box.blockSignals(False)
        self.refresh()

    def _cycle(self):
        self.mode = (self.mode + 1) % 3
        self.show_button.setText(f"Parameters: {self.SHOW[self.mode]}")
        self.refresh()

    def refresh(self, *_):
        info = self.session.joint_info(max(self.joint_box.currentIndex(), 0))
        lines = [f"<b>{info['name']}</b> ({info['display_name']}, {' + '.join(info['motions'])})"]
        if self.mode in (0, 1):
            x, y, z = info["position"]
            lines.append(f"x = {x:.2f} cm, y = {y:.2f} cm, z = {z:.2f} cm")
        if self.mode in (0, 2):
            names = ("θ", "φ", "ψ")
            lines.append(
                ", ".join(f"{n} = {v:.2f}°" for n, v, f in zip(names, info["state"], info["free"]) if f)
                or "no free degrees of freedom"
            )
            lines.append(f"limits: {info['limits']}")
        self.text.setText("<br>".join(lines))


def ask_position(parent, joints: list[str], joint: int, start) -> tuple[str, list[float], object] | None:
    """POSITION (Fig. B.12): the joint, the goal's X, Y, Z (the 3-D cursor's, when there is one)
    and how to choose the elbow/knee swivel."""
    box = QComboBox()
    box.addItems(joints)
    box.setCurrentIndex(joint)
    spins = [QDoubleSpinBox(decimals=2, minimum=-100000, maximum=100000, value=float(v), suffix=" cm") for v in start]
    swivel = QComboBox()
    swivel.addItems(["closest", "largest"])
    swivel.setToolTip("closest: the swivel nearest the present pose; largest: the middle of the widest feasible range")
    dlg = _form(
        parent,
        "Position joint",
        [("joint", box), ("goal X", spins[0]), ("goal Y", spins[1]), ("goal Z", spins[2]), ("swivel", swivel)],
    )
    if dlg.exec() != QDialog.Accepted:
        return None
    return box.currentText(), [sp.value() for sp in spins], swivel.currentText()


class RasterPlayer(QDialog):
    """Plays a raster film (LOAD-RASTER): pictures at their frame rate, looping."""

    def __init__(self, raster, title: str, parent=None):
        super().__init__(parent)
        self.setWindowTitle(f"Raster film — {title}")
        self.raster = raster
        self.index = 0
        self.picture = QLabel()
        self.caption = QLabel()
        lay = QVBoxLayout(self)
        lay.addWidget(self.picture)
        lay.addWidget(self.caption)
        self.timer = QTimer(self)
        self.timer.timeout.connect(self.advance)
        self.show_picture()
        if len(raster) > 1:
            self.timer.start(max(1, round(1000.0 / raster.fps)))
        self.finished.connect(lambda *_: self.timer.stop())

    def show_picture(self):
        img = self.raster.frames[self.index]
        h, w = img.shape[:2]
        self._buffer = img.copy(order="C")
        q = QImage(self._buffer.data, w, h, 3 * w, QImage.Format_RGB888)
        self.picture.setPixmap(QPixmap.fromImage(q))
        self.caption.setText(f"picture {self.index + 1} of {len(self.raster)} · {self.raster.fps:g} fps")

    def advance(self):
        self.index = (self.index + 1) % len(self.raster)
        self.show_picture()
