"""The main window with qtbot: panel rotation and undo, refusals, frame operations, timeline
scrubbing and playback, save/load round trip, unsaved-changes prompt, the --screenshot option."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, Qt  # noqa: E402

from aohm.editor.session import Session  # noqa: E402
from aohm.io.film import load_film  # noqa: E402
from aohm.ui import dialogs  # noqa: E402
from aohm.ui.main_window import MainWindow  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WAVE = ROOT / "films" / "wave.film"


@pytest.fixture
def window(qtbot):
    w = MainWindow(Session())

    def forget_changes(w):  # nothing to ask when the test closes the window
        w.session.mark_saved()

    qtbot.addWidget(w, before_close_func=forget_changes)
    w.show()
    qtbot.waitExposed(w)
    return w


@pytest.fixture
def wave_window(window):
    assert window.open_path(WAVE)
    window.undo_stack.clear()
    return window


def choose_joint(window, name):
    """The joint editor on ``name``, in θ φ ψ (the thesis's parameters; the anatomical rows
    have their own tests in test_joint_editor_anatomical.py)."""
    editor = window.panel.joint_editor
    editor.set_thesis_terms(True)
    editor.joint_box.setCurrentIndex(window.session.skeleton.joint_index(name))
    return editor


def test_opens_with_the_default_figure_and_reports_film_frame_and_count(window):
    s = window.session
    assert len(s.skeleton) == 18 and len(s.film) == 1
    bar = window.message_bar
    assert "untitled" in bar.film_label.text()
    assert "Frame</b> 1 of 1" in bar.frame_label.text()
    assert window.windowTitle() == "AOHM — untitled"


def test_rotate_through_the_panel_then_undo_restores(window):
    s = window.session
    editor = choose_joint(window, "RELBOW")
    j = s.skeleton.joint_index("RELBOW")
    editor.spins[0].setValue(35.0)
    assert s.pose.angles[j, 0] == 35.0 and s.film.angles[0, j, 0] == 35.0
    assert editor.sliders[0].value() == 350
    assert window.undo_stack.count() == 1 and "*" in window.windowTitle()
    window.actions["undo"].trigger()
    assert s.pose.angles[j, 0] == 0.0 and editor.spins[0].value() == 0.0
    assert window.windowTitle() == "AOHM — untitled"
    window.actions["redo"].trigger()
    assert s.pose.angles[j, 0] == 35.0


def test_ctrl_z_and_ctrl_shift_z_are_the_shortcuts(window):
    assert window.actions["undo"].shortcut().toString() == "Ctrl+Z"
    assert window.actions["redo"].shortcut().toString() == "Ctrl+Shift+Z"


def test_a_slider_drag_is_one_undo_step(window):
    s = window.session
    editor = choose_joint(window, "LKNEE")
    slider = editor.sliders[0]
    slider.setSliderDown(True)  # the press starts the gesture
    editor._start_gesture(0)
    for v in range(10, 610, 50):
        slider.setValue(v)
    editor._end_gesture(0)
    slider.setSliderDown(False)
    j = s.skeleton.joint_index("LKNEE")
    assert s.pose.angles[j, 0] == pytest.approx(56.0)
    assert window.undo_stack.count() == 1
    window.undo_stack.undo()
    assert s.pose.angles[j, 0] == 0.0


def test_a_slider_dragged_back_to_its_start_leaves_no_undo_step(window):
    s = window.session
    editor = choose_joint(window, "LKNEE")
    slider = editor.sliders[0]
    slider.setSliderDown(True)
    editor._start_gesture(0)
    for v in (100, 300, 100, 0):
        slider.setValue(v)
    editor._end_gesture(0)
    slider.setSliderDown(False)
    assert s.pose.angles[s.skeleton.joint_index("LKNEE"), 0] == 0.0
    assert window.undo_stack.count() == 0 and not s.modified
    assert window.windowTitle() == "AOHM — untitled"


def test_a_rotation_past_the_limit_patch_stops_at_its_boundary_and_says_what_is_allowed(window):
    from aohm.editor.dof_limits import allowed_intervals
    from aohm.model.pose import limit_mask

    s = window.session
    editor = choose_joint(window, "UPPERTORSO")
    j = s.skeleton.joint_index("UPPERTORSO")
    editor.spins[1].setValue(10.0)  # lean direction a little off the vertex meridian
    allowed = allowed_intervals(s.skeleton, j, s.pose.angles[j], 0)
    editor.spins[0].setValue(70.0)  # 70° forward bend: outside the limit patch
    text, level = window.message_bar.last_message
    top = max(b for a, b in allowed if a <= 70.0) if any(a <= 70 for a, b in allowed) else allowed[0][0]
    theta = s.pose.angles[j, 0]
    assert theta == pytest.approx(top, abs=1e-6) and theta < 70.0
    assert limit_mask(s.skeleton, s.pose.angles[None]).all()
    assert level == "warning" and text.startswith(f"UPPERTORSO θ stops at {theta:.4g}° here: allowed ")
    assert "at φ = 10°" in text
    assert editor.spins[0].value() == pytest.approx(theta, abs=0.01)  # the box shows what the figure takes
    assert window.undo_stack.count() == 2


def test_typed_160_on_relbow_theta_ends_at_145_with_the_message(window, qtbot):
    s = window.session
    editor = choose_joint(window, "RELBOW")
    j = s.skeleton.joint_index("RELBOW")
    box = editor.spins[0]
    box.setFocus()
    box.selectAll()
    qtbot.keyClicks(box, "160")
    qtbot.keyClick(box, Qt.Key_Return)
    assert s.pose.angles[j, 0] == 145.0
    assert box.value() == 145.0 and editor.sliders[0].value() == 1450
    text, level = window.message_bar.last_message
    assert level == "warning" and "RELBOW θ stops at 145° here: allowed 0–145°" in text
    assert window.undo_stack.count() == 1
    # typed again at the boundary: the same message, no new undo step
    box.selectAll()
    qtbot.keyClicks(box, "170")
    qtbot.keyClick(box, Qt.Key_Return)
    assert s.pose.angles[j, 0] == 145.0 and window.undo_stack.count() == 1
    assert "stops at 145°" in window.message_bar.last_message[0]


def test_a_slider_dragged_past_a_limit_holds_at_the_boundary(window):
    s = window.session
    editor = choose_joint(window, "RKNEE")
    j = s.skeleton.joint_index("RKNEE")
    slider = editor.sliders[0]
    slider.setSliderDown(True)
    editor._start_gesture(0)
    for v in (500, 1000, 1390, 1400):
        slider.setValue(v)
    assert s.pose.angles[j, 0] == 140.0 and slider.value() == 1400
    editor._end_gesture(0)
    slider.setSliderDown(False)
    assert window.undo_stack.count() == 1


def test_flexion_joint_has_no_phi_control(window):
    editor = choose_joint(window, "RKNEE")
    assert editor.spins[0].isEnabled() and not editor.spins[1].isEnabled() and editor.spins[2].isEnabled()
    assert editor.sliders[0].maximum() == 1400  # the knee's θ range, in tenths of a degree


def test_translate_body_through_the_panel(window):
    s = window.session
    window.panel.translate_editor.spins[0].setValue(12.5)
    assert s.pose.root[0] == 12.5
    window.undo_stack.undo()
    assert s.pose.root[0] == 0.0


def test_frame_operations_through_actions(wave_window, monkeypatch):
    w, s = wave_window, wave_window.session
    choose_joint(w, "RELBOW").spins[0].setValue(20.0)
    w.actions["save_frame"].trigger()
    assert len(s.film) == 6 and s.current == 6
    monkeypatch.setattr(dialogs, "ask_int", lambda *a, **k: 2)
    w.actions["insert_frame"].trigger()
    assert len(s.film) == 7 and s.current == 2
    monkeypatch.setattr(dialogs, "ask_two_frames", lambda *a, **k: (4, 1))
    w.actions["copy_frame"].trigger()
    assert np.array_equal(s.film.angles[0], s.film.angles[3])
    monkeypatch.setattr(dialogs, "ask_two_frames", lambda *a, **k: (2, 3))
    monkeypatch.setattr(dialogs, "confirm", lambda *a, **k: True)
    w.actions["delete_frame"].trigger()
    assert len(s.film) == 5
    monkeypatch.setattr(dialogs, "ask_int", lambda *a, **k: 4)
    w.actions["load_frame"].trigger()
    assert s.current == 4
    w.actions["set_key"].trigger()
    assert not s.film.is_key(4)
    assert "Frame</b> 4 of 5 (inbetween)" in w.message_bar.frame_label.text()
    for _ in range(w.undo_stack.count()):
        w.undo_stack.undo()
    assert np.array_equal(s.film.angles, load_film(WAVE).angles) and len(s.film) == 5


def test_delete_asks_for_confirmation(wave_window, monkeypatch):
    monkeypatch.setattr(dialogs, "ask_two_frames", lambda *a, **k: (1, 5))
    monkeypatch.setattr(dialogs, "confirm", lambda *a, **k: False)
    wave_window.actions["delete_frame"].trigger()
    assert len(wave_window.session.film) == 5


def test_timeline_scrub_and_frame_box(wave_window, qtbot):
    w, s = wave_window, wave_window.session
    strip = w.timeline.strip
    qtbot.mouseClick(strip, Qt.LeftButton, pos=QPoint(int(strip.x_of(3)), strip.height() // 2))
    assert s.current == 3 and s.pose == s.film.load_frame(3)
    assert w.timeline.frame_box.value() == 3
    w.timeline.frame_box.setValue(5)
    assert s.current == 5
    assert "Frame</b> 5 of 5" in w.message_bar.frame_label.text()


def test_play_advances_frames_and_stop(wave_window, qtbot):
    w, s = wave_window, wave_window.session
    w.actions["animate"].trigger()
    assert w.timeline.playing and w.timeline.clock.timer.interval() == 40  # 25 fps
    seen = set()
    s.events.frame.connect(seen.add)
    qtbot.waitUntil(lambda: len(seen) >= 3, timeout=5000)
    w.actions["animate"].trigger()
    assert not w.timeline.playing


def test_frame_rate_sets_the_playback_interval(wave_window, monkeypatch):
    w = wave_window
    monkeypatch.setattr(dialogs, "ask_float", lambda *a, **k: 10.0)
    w.actions["frame_rate"].trigger()
    assert w.session.film.fps == 10.0 and "10 fps" in w.message_bar.frame_label.text()
    w.actions["animate"].trigger()
    assert w.timeline.clock.timer.interval() == 100
    w.actions["animate"].trigger()


def test_save_and_load_round_trip(window, tmp_path, monkeypatch):
    s = window.session
    choose_joint(window, "RSHOULDER").spins[2].setValue(25.0)
    window.actions["save_frame"].trigger()
    out = tmp_path / "round.film"
    monkeypatch.setattr(dialogs, "ask_save_path", lambda *a, **k: str(out))
    window.actions["save_film"].trigger()
    assert out.exists() and not s.modified and "round.film" in window.windowTitle()
    saved = s.film.copy()
    window.actions["init_film"].trigger()
    assert len(s.film) == 1
    monkeypatch.setattr(dialogs, "ask_open_path", lambda *a, **k: str(out))
    window.actions["load_film"].trigger()
    assert np.array_equal(s.film.angles, saved.angles) and np.array_equal(s.film.keys, saved.keys)
    assert s.name == "round.film" and not s.modified


def test_a_bad_film_is_a_message_not_a_traceback(window, tmp_path):
    bad = tmp_path / "broken.film"
    bad.write_text("AOHM-FILM 1\nfps 25\nfigure default\njoints 1 WAIST\nframes 1\nK 0 0\n")
    assert not window.open_path(bad)
    text, level = window.message_bar.last_message
    assert level == "error" and "broken.film" in text
    assert len(window.session.film) == 1


def test_unsaved_changes_prompt_on_close(window, monkeypatch):
    choose_joint(window, "RELBOW").spins[0].setValue(15.0)
    asked = []
    monkeypatch.setattr(dialogs, "ask_save_changes", lambda *a: asked.append(a) or "cancel")
    assert not window.close()
    assert asked and window.isVisible()
    monkeypatch.setattr(dialogs, "ask_save_changes", lambda *a: "discard")
    assert window.close()


def test_every_function_of_the_manual_is_enabled(window):
    for name in (
        "position",
        "do_com",
        "change_par",
        "define_com",
        "del_com",
        "walk",
        "interpolate",
        "import_bvh",
        "export_bvh",
        "export_images",
        "load_raster",
        "frame_figure",
        "onion",
    ):
        assert window.actions[name].isEnabled(), name


def test_joint_info_dialog_shows_coordinates_and_angles(wave_window):
    w = wave_window
    w.session.select("RELBOW")
    w.actions["info"].trigger()
    dlg = w.frames.info_dialog
    text = dlg.text.text()
    assert "RELBOW" in text and "x =" in text and "θ =" in text
    dlg._cycle()
    assert "x =" in dlg.text.text() and "θ =" not in dlg.text.text()
    dlg.accept()


def test_screenshot_option_writes_the_window_picture(tmp_path):
    out = tmp_path / "shot.png"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "aohm",
            "gui",
            str(WAVE),
            "--screenshot",
            str(out),
            "--quit-after",
            "300",
            "--size",
            "900x600",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    from PySide6.QtGui import QImage

    img = QImage(str(out))
    assert (img.width(), img.height()) == (900, 600)


def test_gui_with_a_missing_or_bad_film_exits_2_without_traceback(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "aohm", "gui", str(tmp_path / "none.film")], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 2 and "no such file" in r.stderr and "Traceback" not in r.stderr
    bad = tmp_path / "bad.film"
    bad.write_text("not a film\n")
    r = subprocess.run(
        [sys.executable, "-m", "aohm", "gui", str(bad), "--quit-after", "100"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and "bad.film" in r.stderr and "Traceback" not in r.stderr


def test_dropping_a_film_on_the_window_opens_it(window):
    from PySide6.QtCore import QMimeData, QPointF, QUrl
    from PySide6.QtGui import QDropEvent

    data = QMimeData()
    data.setUrls([QUrl.fromLocalFile(str(WAVE))])
    event = QDropEvent(QPointF(10, 10), Qt.CopyAction, data, Qt.LeftButton, Qt.NoModifier)
    window.dropEvent(event)
    assert window.session.name == "wave.film" and len(window.session.film) == 5


def test_timeline_right_click_offers_the_frame_operations(wave_window):
    strip = wave_window.timeline.strip
    wave_window.frames.timeline_menu(QPoint(int(strip.x_of(4)), 5))
    menu = wave_window.frames.timeline_popup
    assert wave_window.session.current == 4
    texts = [a.text() for a in menu.actions()]
    assert "KEY ◆" in texts and "DELETE…" in texts
    menu.close()


def test_gui_without_a_display_says_so(tmp_path):
    import os

    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    r = subprocess.run(
        [sys.executable, "-m", "aohm", "gui", str(WAVE)], capture_output=True, text=True, timeout=60, env=env
    )
    assert r.returncode == 2 and "no display" in r.stderr and "Traceback" not in r.stderr


def test_view_menu_frames_the_figure_or_the_whole_walk(window):
    assert window.open_path(ROOT / "films" / "walk.film")
    window.session.go_to(len(window.session.film) // 2)
    side = lambda: window.canvas.views.cameras["side"].half_height  # noqa: E731
    window.actions["frame_figure"].trigger()
    figure = side()
    window.actions["frame_film"].trigger()
    assert side() > 1.5 * figure  # the walk's 2.4 m of path is wider than one pose
    window.actions["frame_figure"].trigger()
    assert side() == pytest.approx(figure)


def test_stepping_through_the_film_reads_none_of_it(wave_window, monkeypatch):
    """Playback: a frame change costs the timeline, the message bar and the canvas O(1) — no
    key-frame lists and no checksum of the film (a capture has thousands of frames)."""
    import aohm.render.scene as scene_module
    from aohm.model.film import Film

    s = wave_window.session
    reads = []
    real = Film.key_numbers
    monkeypatch.setattr(Film, "key_numbers", property(lambda f: reads.append(1) or real.fget(f)))
    monkeypatch.setattr(scene_module, "film_token", lambda f: reads.append(2) or (id(f),))
    for n in (2, 3, 4, 5, 1):
        s.go_to(n)
        assert wave_window.timeline.strip.current == n and wave_window.canvas.scene.current == n
        assert f"Frame</b> {n} of 5" in wave_window.message_bar.frame_label.text()
    assert reads == []
    wave_window.actions["set_key"].trigger()  # an edit: the strip shows the new key marks
    assert 1 not in wave_window.timeline.strip.keys


def test_a_failed_screenshot_leaves_the_old_file_whole(window, tmp_path, monkeypatch):
    import aohm.io.atomic as atomic
    from aohm.errors import AohmError

    out = tmp_path / "shot.png"
    window.save_screenshot(out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    out.write_bytes(b"old")
    bad = tmp_path / "shot.nosuchformat"
    bad.write_bytes(b"old")
    with pytest.raises(AohmError, match="could not encode"):
        window.save_screenshot(bad)
    assert bad.read_bytes() == b"old"
    seen = []
    monkeypatch.setattr(atomic, "write_atomic", lambda path, data: seen.append((path, data[:4])))
    window.save_screenshot(out)  # the picture goes through the atomic writer
    assert seen == [(out, b"\x89PNG")] and out.read_bytes() == b"old"
