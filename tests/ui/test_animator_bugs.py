"""The bugs an animator met trying the editor, each pinned by a test that
failed before its fix."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from ui.conftest import put_film  # noqa: E402

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402

from aohm.ui import dialogs  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WAVE = ROOT / "films" / "wave.film"


@pytest.fixture
def window(open_window, qtbot):
    w = open_window(size=(1400, 900))
    w.activateWindow()
    qtbot.waitActive(w)
    return w


def test_ctrl_z_in_a_focused_spin_box_undoes_the_windows_last_edit(window, qtbot):
    s = window.session
    j = s.skeleton.joint_index("RELBOW")
    s.select(j)
    box = window.panel.joint_editor.spins[0]
    before = s.pose.angles[j].copy()
    box.setFocus()
    qtbot.waitUntil(lambda: window.focusWidget() is box)
    box.lineEdit().selectAll()
    QTest.keyClicks(box, "40")
    QTest.keyClick(box, Qt.Key_Return)
    assert s.pose.angles[j, 0] == pytest.approx(40.0) and window.undo_stack.index() == 1
    QTest.keyClick(box, Qt.Key_Z, Qt.ControlModifier)  # the box still has the focus
    assert window.undo_stack.index() == 0
    assert np.array_equal(s.pose.angles[j], before)
    assert box.value() == pytest.approx(before[0])  # the box shows the pose again
    QTest.keyClick(box, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    assert window.undo_stack.index() == 1 and s.pose.angles[j, 0] == pytest.approx(40.0)


def test_scrubbing_from_a_keys_frame_goes_through_the_frames_and_leaves_the_key(window):
    put_film(window, 30, [1, 10, 20, 30])
    s, strip = window.session, window.timeline.strip
    assert s.current == 1
    y = strip.height() // 2
    seen = []
    s.events.frame.connect(seen.append)
    QTest.mousePress(strip, Qt.LeftButton, Qt.NoModifier, QPoint(int(strip.x_of(1)), y))  # on key 1's ◆
    for n in (4, 7, 10):
        QTest.mouseMove(strip, QPoint(int(strip.x_of(n)), y), 0)
    QTest.mouseRelease(strip, Qt.LeftButton, Qt.NoModifier, QPoint(int(strip.x_of(10)), y))
    assert s.film.key_numbers == [1, 10, 20, 30]
    assert window.undo_stack.count() == 0  # no "move key-frame 1 later by 9 frames"
    assert s.current == 10 and 4 in seen and 7 in seen  # it scrubbed


def cameras(window):
    return {n: c.matrix(1.5).copy() for n, c in window.canvas.views.cameras.items()}


@pytest.mark.parametrize("edit", ["save_frame", "insert", "interpolate", "rotate"])
def test_undo_leaves_every_view_where_the_animator_put_it(open_window, monkeypatch, edit):
    window = open_window(film=WAVE, size=(1400, 900))
    c, s = window.canvas, window.session
    c.views.cameras["front"].zoom(1.6)  # the animator's own framing
    c.views.cameras["iso"].orbit(40, 10)
    c.views.cameras["side"].pan(30, -20, 400)
    c.repaint()
    before = cameras(window)
    if edit == "save_frame":
        window.actions["save_frame"].trigger()
    elif edit == "insert":
        monkeypatch.setattr(dialogs, "ask_int", lambda *a, **k: 2)
        window.actions["insert_frame"].trigger()
    elif edit == "interpolate":
        monkeypatch.setattr(dialogs, "ask_interpolation", lambda parent, modes: (3, "linear"))
        window.actions["interpolate"].trigger()
    else:
        window.rotate(s.skeleton.joint_index("RELBOW"), 0, 50.0)
    assert window.undo_stack.index() == 1
    window.actions["undo"].trigger()
    c.repaint()
    after = cameras(window)
    assert all(np.allclose(before[n], after[n]) for n in before)
    window.actions["redo"].trigger()
    c.repaint()
    assert all(np.allclose(before[n], m) for n, m in cameras(window).items())


@pytest.mark.parametrize("follow", [False, True])
def test_dragging_the_waist_moves_the_body_as_far_as_the_pointer(window, follow):
    """Follow the body on, the camera followed the body the drag moved, which moved the goal
    read through it: 25 px took the WAIST 65 cm down through the floor. Off, a press a few
    pixels off the joint made it jump to the pointer first."""
    c, s = window.canvas, window.session
    # a free body: with Keep support the feet stay where they stand, and the ankles' 20° of
    # dorsiflexion stop a waist dragged straight down short of the pointer (docs/body.md)
    window.actions["keep_support"].trigger()
    assert not s.keep_support
    if follow:
        window.actions["follow"].trigger()
    c.repaint()
    j = s.skeleton.joint_index("WAIST")
    w, h = c._device_size()
    vp = dict(c.views.viewports(w, h))["front"]
    cam = c.views.cameras["front"]
    px = cam.project(c.scene.posed.positions[j : j + 1], vp)[0]
    r = c.devicePixelRatioF()
    start = QPoint(round(px[0] / r) + 5, round(px[1] / r) - 4)  # inside the pick radius
    before = s.pose.root.copy()
    QTest.mousePress(c, Qt.LeftButton, Qt.NoModifier, start)
    for k in range(1, 26):
        QTest.mouseMove(c, start + QPoint(0, k))
        c.repaint()  # the canvas follows when it paints
    QTest.mouseRelease(c, Qt.LeftButton, Qt.NoModifier, start + QPoint(0, 25))
    cm_per_px = 2 * cam.half_height / cam.scale / vp[3] * r
    moved = s.pose.root - before
    assert moved[1] == pytest.approx(-25 * cm_per_px, abs=cm_per_px)
    assert moved[0] == pytest.approx(0, abs=cm_per_px) and moved[2] == pytest.approx(0, abs=1e-6)
    assert window.undo_stack.count() == 1


def test_save_dialogs_start_in_the_folder_last_saved_to_not_the_captures_data_folder(
    open_window, tmp_path, monkeypatch
):
    from aohm.io.bvh_export import save_bvh
    from aohm.io.film import load_film

    data, work = tmp_path / "captures" / "data", tmp_path / "work"
    data.mkdir(parents=True)
    work.mkdir()
    save_bvh(load_film(WAVE), data / "capture.bvh")
    window = open_window()
    asked = []

    def ask(parent, title="Save film", filter="", directory="", suffix=".film"):
        asked.append(Path(directory).parent)
        return str(work / f"out{suffix or '.mp4'}")

    monkeypatch.setattr(dialogs, "ask_save_path", ask)
    window.actions["save_film_as"].trigger()  # saved once, in work/
    assert (work / "out.film").exists()
    assert window.open_path(data / "capture.bvh")  # then a capture from its data folder
    window.actions["save_film_as"].trigger()
    window.actions["export_bvh"].trigger()
    assert asked == [Path.cwd(), work, work]
    later = open_window()  # and in the next run of the editor
    monkeypatch.setattr(dialogs, "ask_save_path", ask)
    later.actions["save_film_as"].trigger()
    assert asked[-1] == work


def answer_interpolation(count=None, mode=None, seen=None):
    """Answer the INTER-POL dialog when it opens: note what it shows, then type ``count`` and
    choose ``mode`` (None: leave them) and press OK."""
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication, QComboBox, QDialog, QSpinBox

    def answer():
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, QDialog):
            QTimer.singleShot(20, answer)
            return
        box, modes = dlg.findChild(QSpinBox), dlg.findChild(QComboBox)
        if seen is not None:
            seen.append((box.value(), modes.currentText()))
        if count is not None:
            box.setValue(count)
        if mode is not None:
            modes.setCurrentText(mode)
        dlg.accept()

    QTimer.singleShot(0, answer)


def test_inter_pol_opens_with_the_last_inbetween_count_and_mode(open_window):
    window = open_window(film=WAVE)
    s = window.session
    seen = []
    answer_interpolation(7, "linear", seen)
    window.actions["interpolate"].trigger()
    gaps = np.diff(s.film.key_numbers)
    assert (gaps == 8).all()
    answer_interpolation(seen=seen)  # opened again: OK as it shows
    window.actions["interpolate"].trigger()
    assert seen[1] == (7, "linear")
    assert (np.diff(s.film.key_numbers) == 8).all()


def test_do_com_lists_what_each_command_does_and_applies_the_chosen_one(window):
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication, QDialog, QLabel, QListWidget

    s = window.session
    before = s.pose.copy()
    shown = {}

    def choose():
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, QDialog):
            QTimer.singleShot(20, choose)
            return
        try:
            rows = dlg.findChild(QListWidget)
            shown["rows"] = [rows.item(i).text() for i in range(rows.count())]
            crouch = next(i for i, t in enumerate(shown["rows"]) if t.startswith("CROUCH"))
            rows.setCurrentRow(crouch)
            shown["about"] = [label.text() for label in dlg.findChildren(QLabel)]
        finally:
            dlg.accept()  # never left open, whatever it holds

    QTimer.singleShot(0, choose)
    window.actions["do_com"].trigger()
    assert "rows" in shown, "DO-COM showed no list of commands"
    assert "CROUCH — A deep crouch with the feet flat where they stand; arms forward for balance." in shown["rows"]
    assert "STEP-LEFT — The mirror of STEP-RIGHT." in shown["rows"]
    assert all(" — " in row for row in shown["rows"])  # every row says what it does
    # the chosen command's whole description is shown below the list
    assert any("A deep crouch with the feet flat where they stand" in t for t in shown["about"])
    assert s.pose != before and "CROUCH" in window.undo_stack.text(0)


FAR_CAPTURE = """HIERARCHY
ROOT Hips
{
  OFFSET 10 90 -414
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg
  {
    OFFSET 10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftLeg
    {
      OFFSET 0 -45 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 -45 0
      }
    }
  }
  JOINT RightUpLeg
  {
    OFFSET -10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightLeg
    {
      OFFSET 0 -45 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      End Site
      {
        OFFSET 0 -45 0
      }
    }
  }
  JOINT Spine
  {
    OFFSET 0 20 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 60 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.04
10 90 -414 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0
20 90 -414 0 0 0 10 0 0 0 0 0 0 0 0 0 0 0 0 0 0
"""


@pytest.mark.parametrize("choice", ["default", "this"])
def test_init_film_after_a_capture_asks_the_figure_and_stands_it_at_the_origin(
    open_window, tmp_path, monkeypatch, choice
):
    from aohm.kinematics.fk import forward_pose

    path = tmp_path / "far.bvh"
    path.write_text(FAR_CAPTURE)
    window = open_window(film=path)
    s = window.session
    assert len(s.skeleton) == 6 and s.film.roots[0][2] == pytest.approx(-414)
    asked = []
    monkeypatch.setattr(dialogs, "ask_figure", lambda parent, this: asked.append(this) or choice)
    monkeypatch.setattr(dialogs, "ask_save_changes", lambda *a: "discard")
    window.actions["init_film"].trigger()
    assert asked and "6 joints" in asked[0]
    assert len(s.film) == 1
    if choice == "default":
        assert s.film.figure == "default" and len(s.skeleton) == len(window.canvas.scene.skeleton) > 6
    else:
        assert len(s.skeleton) == 6
    posed = forward_pose(s.skeleton, s.pose)
    lowest = min(posed.positions[:, 1].min(), posed.effectors[:, 1].min())
    assert lowest == pytest.approx(0.0, abs=1e-9)  # on the floor
    assert abs(posed.positions[0, 0]) < 1e-9 and abs(posed.positions[0, 2]) < 1e-9  # at the origin
    assert window.canvas.figure_in_view()
    window.actions["undo"].trigger()
    assert len(s.skeleton) == 6 and len(s.film) == 2


def test_init_film_on_the_default_figure_asks_nothing(window, monkeypatch):
    from aohm.model.pose import Pose

    monkeypatch.setattr(dialogs, "ask_figure", lambda *a: pytest.fail("asked which figure"))
    window.actions["init_film"].trigger()
    assert window.session.pose == Pose.initial(window.session.skeleton)
