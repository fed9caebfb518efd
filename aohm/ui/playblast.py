"""File → Export images/video: the playblast. A dialog asks for the file (PNG, a folder of
numbered PNGs, GIF or MP4), the view (the multi-view or one of its four), the picture size,
the frames and the video's frame rate, and whether to draw the joint dots, the onion skin and
the selected joint's path — all off unless asked for, as in ``aohm render``. The pictures are
``aohm render``'s own (:func:`aohm.render.offscreen.export`, each view framed on the whole
film), so a playblast frame is the same, pixel for pixel, as ``aohm render --frame N`` of it
with the same view and size: the canvas's handles, selection and camera are not in them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFormLayout,
    QHBoxLayout,
    QLineEdit,
    QPushButton,
    QSpinBox,
    QWidget,
)

from aohm.errors import AohmError
from aohm.io.bounds import FPS_RANGE
from aohm.io.raster import raster_kind
from aohm.render.offscreen import MAX_SIZE, export
from aohm.ui import dialogs

#: The views a playblast draws (``aohm render --view``), in the animator's words.
VIEWS = (
    ("quad", "Multi-view (top, isometric, front, side)"),
    ("front", "Front"),
    ("side", "Side"),
    ("top", "Top"),
    ("iso", "Isometric"),
)


@dataclass
class Playblast:
    """What the dialog asked for."""

    path: str
    view: str = "quad"
    width: int = 640
    height: int = 480
    first: int = 1
    last: int = 1
    fps: float = 25.0
    markers: bool = False
    onion: bool = False
    path_joint: int | None = None
    perspective: bool = False
    scale_percent: float = 100.0


def run(film, blast: Playblast, progress=None) -> int:
    """Draw the playblast; returns the number of pictures written (RenderError, FormatError,
    FrameNumberError for what cannot be done, nothing left on disk then)."""
    raster_kind(blast.path)
    one = blast.first == blast.last and raster_kind(blast.path) == "png"
    return export(
        film,
        blast.path,
        blast.width,
        blast.height,
        layout=blast.view,
        perspective=blast.perspective,
        scale_percent=blast.scale_percent,
        frame=blast.first if one else None,
        frames=None if one else (blast.first, blast.last),
        onion=3 if blast.onion else 0,
        path_joint=blast.path_joint,
        progress=progress,
        markers=blast.markers,
        fill_views=True,
        fps=blast.fps,
    )


class PlayblastDialog(QDialog):
    """The playblast's questions, with the window's present choices as the answers offered."""

    def __init__(
        self, parent, blast: Playblast, frames: int, joint: int | None, joint_name: str | None, save_folder: str
    ):
        super().__init__(parent)
        self.setWindowTitle("Export images/video")
        self.frames = frames
        form = QFormLayout(self)
        row = QWidget()
        h = QHBoxLayout(row)
        h.setContentsMargins(0, 0, 0, 0)
        self.path_edit = QLineEdit(blast.path)
        browse = QPushButton("Browse…")
        browse.clicked.connect(lambda: self._browse(save_folder))
        h.addWidget(self.path_edit, 1)
        h.addWidget(browse)
        form.addRow("file (.png, .gif, .mp4 or a folder)", row)
        self.view_box = QComboBox()
        for key, words in VIEWS:
            self.view_box.addItem(words, key)
        keys = [k for k, _ in VIEWS]
        self.view_box.setCurrentIndex(keys.index(blast.view) if blast.view in keys else 0)
        form.addRow("view", self.view_box)
        size = QWidget()
        hs = QHBoxLayout(size)
        hs.setContentsMargins(0, 0, 0, 0)
        self.width_box, self.height_box = QSpinBox(), QSpinBox()
        for box, v in ((self.width_box, blast.width), (self.height_box, blast.height)):
            box.setRange(16, MAX_SIZE)
            box.setValue(int(v))
            box.setSuffix(" px")
            hs.addWidget(box)
        form.addRow("size (width × height)", size)
        rng = QWidget()
        hr = QHBoxLayout(rng)
        hr.setContentsMargins(0, 0, 0, 0)
        self.first_box, self.last_box = QSpinBox(), QSpinBox()
        for box, v in ((self.first_box, blast.first), (self.last_box, blast.last)):
            box.setRange(1, max(frames, 1))
            box.setValue(int(v))
            hr.addWidget(box)
        form.addRow(f"frames (1 to {frames})", rng)
        self.fps_box = QDoubleSpinBox()
        self.fps_box.setRange(0.01, 1000.0)
        self.fps_box.setDecimals(3)
        self.fps_box.setValue(float(blast.fps))
        self.fps_box.setSuffix(" fps")
        self.fps_box.setToolTip(f"the video's frame rate (a film's own is {FPS_RANGE})")
        form.addRow("frame rate", self.fps_box)
        self.markers_box = QCheckBox("joint dots")
        self.markers_box.setChecked(blast.markers)
        self.onion_box = QCheckBox("onion skin (3 frames each side)")
        self.onion_box.setChecked(blast.onion)
        self.path_box = QCheckBox(f"motion path of {joint_name}" if joint_name else "motion path (select a joint)")
        self.path_box.setEnabled(joint_name is not None)
        self.path_box.setChecked(blast.path_joint is not None and joint_name is not None)
        self.perspective_box = QCheckBox("perspective")
        self.perspective_box.setChecked(blast.perspective)
        for b in (self.markers_box, self.onion_box, self.path_box, self.perspective_box):
            form.addRow("", b)
        buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel)
        buttons.button(QDialogButtonBox.Ok).setText("Export")
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)
        self._joint = joint
        self._scale = blast.scale_percent

    def _browse(self, folder: str) -> None:
        path = dialogs.ask_save_path(
            self, "Export images or video", dialogs.RASTER_FILTER, self.path_edit.text() or folder, suffix=""
        )
        if path:
            self.path_edit.setText(path)

    def answer(self) -> Playblast:
        first, last = self.first_box.value(), self.last_box.value()
        return Playblast(
            path=self.path_edit.text().strip(),
            view=self.view_box.currentData(),
            width=self.width_box.value(),
            height=self.height_box.value(),
            first=min(first, last),
            last=max(first, last),
            fps=self.fps_box.value(),
            markers=self.markers_box.isChecked(),
            onion=self.onion_box.isChecked(),
            path_joint=self._joint if self.path_box.isChecked() else None,
            perspective=self.perspective_box.isChecked(),
            scale_percent=self._scale,
        )


def offered(window, path: str) -> Playblast:
    """The answers the dialog starts with: the window's view, perspective and SCALE, the
    timeline's selected range (else the whole film), the film's fps; dots and onion skin off."""
    s = window.session
    views = window.canvas.views
    n = len(s.film)
    sel = window.timeline.selection
    first, last = sel if sel is not None and sel[1] > sel[0] else (1, max(n, 1))
    return Playblast(
        path=path,
        view=views.layout,
        first=int(first),
        last=int(last),
        fps=float(s.film.fps),
        perspective=bool(views.perspective),
        scale_percent=float(views.scale_percent),
    )


def ask(window, path: str) -> Playblast | None:
    """The dialog (tests replace this function to answer it)."""
    s = window.session
    blast = offered(window, path)
    name = s.skeleton.names[s.selected] if s.selected is not None else None
    dlg = PlayblastDialog(window, blast, len(s.film), s.selected, name, str(Path(path).parent))
    if dlg.exec() != QDialog.Accepted:
        return None
    answer = dlg.answer()
    if not answer.path:
        raise AohmError("export images/video: give a file name (.png, .gif, .mp4) or a folder")
    return answer
