"""Joint positioning, menu commands, WALK, interpolation and BVH/raster exchange in the window."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from aohm.editor.session import Session  # noqa: E402
from aohm.kinematics.fk import forward  # noqa: E402
from aohm.ui import dialogs, playblast  # noqa: E402
from aohm.ui.main_window import MainWindow  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WAVE = ROOT / "films" / "wave.film"


@pytest.fixture
def window(qtbot, monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))  # the animator's m-com file
    w = MainWindow(Session())

    def forget_changes(w):
        w.session.mark_saved()

    qtbot.addWidget(w, before_close_func=forget_changes)
    w.show()
    qtbot.waitExposed(w)
    return w


def position_of(session, name):
    return np.array(session.joint_info(name)["position"])


def need(window, action):
    if not window.actions[action].isEnabled():
        pytest.skip(f"{action}: {window.actions[action].toolTip()}")


def test_joint_drag_is_live_and_one_undo_step(window):
    need(window, "position")
    s, c = window.session, window.canvas
    j = s.skeleton.joint_index("RWRIST")
    start = position_of(s, "RWRIST")
    before = s.pose.copy()
    c.jointDragStarted.emit(j)
    goals = [start + [0, 3 * k, 2 * k] for k in range(1, 6)]
    for g in goals:
        c.jointDragged.emit(j, g)
        assert np.allclose(position_of(s, "RWRIST"), g, atol=1e-6)  # the pose follows the drag live
        assert c.scene.swivel is not None  # the elbow circle is shown
    c.jointDragFinished.emit(j, goals[-1])
    assert s.selected == j and c.scene.swivel is None
    assert window.undo_stack.count() == 1
    window.undo_stack.undo()
    assert s.pose == before


def test_separate_joint_drags_are_separate_undo_steps(window, monkeypatch):
    """Each drag takes a fresh gesture token: 20 drags are 20 undo steps, not merged. A token
    made from the id of a freed object was reused (CPython hands the address out again), so
    many drags became one step; the window must not depend on object identities for it."""
    import aohm.ui.positioning as mw

    monkeypatch.setattr(mw, "id", lambda obj: 1, raising=False)  # a freed object's id, reused
    s, c = window.session, window.canvas
    j = s.skeleton.joint_index("RWRIST")
    poses = [s.pose.copy()]
    for _ in range(20):
        goal = position_of(s, "RWRIST") + [0, 0.5, 0.25]
        c.jointDragStarted.emit(j)
        c.jointDragged.emit(j, goal)
        c.jointDragged.emit(j, goal + [0, 0.5, 0])
        c.jointDragFinished.emit(j, goal + [0, 0.5, 0])
        poses.append(s.pose.copy())
    assert window.undo_stack.count() == 20
    for k in range(20, 0, -1):
        window.undo_stack.undo()
        assert s.pose == poses[k - 1]


def test_dragging_the_head_or_the_waist_is_not_an_error(window):
    need(window, "position")
    s, c = window.session, window.canvas
    for name, delta in (("WAIST", [5.0, 0, 0]), ("NECK", [0, 0, 1.0])):
        j = s.skeleton.joint_index(name)
        goal = position_of(s, name) + delta
        c.jointDragStarted.emit(j)
        c.jointDragged.emit(j, goal)
        c.jointDragFinished.emit(j, goal)
        assert window.message_bar.last_message[1] != "error", window.message_bar.last_message
    # Keep support (the window's default): the feet stay, so the straight legs lean to carry the
    # waist 5 cm aside, which lowers it a little (0.15 cm) instead of sliding the feet with it
    assert np.allclose(s.pose.root, [5.0, 100.0, 0.0], atol=0.2)
    assert s.pose.root[1] < 100.0


def test_canvas_click_selects_the_joint_in_the_panel(window):
    j = window.session.skeleton.joint_index("LKNEE")
    window.canvas.jointClicked.emit(j)
    assert window.session.selected == j
    assert window.panel.joint_editor.joint_box.currentIndex() == j


def test_position_at_the_cursor_and_an_unreachable_goal(window, monkeypatch):
    need(window, "position")
    s = window.session
    s.select("RWRIST")
    window.actions["cursor"].trigger()
    assert np.allclose(window.canvas.scene.cursor, position_of(s, "RWRIST"))
    goal = [-30.0, 100.0, 30.0]
    seen = {}

    def answer(parent, joints, joint, start):
        seen["start"] = list(start)
        return "RWRIST", goal, "closest"

    monkeypatch.setattr(dialogs, "ask_position", answer)
    window.actions["position"].trigger()
    assert np.allclose(seen["start"], window.canvas.scene.cursor)
    assert np.allclose(position_of(s, "RWRIST"), goal, atol=1e-6)
    before = s.pose.copy()
    monkeypatch.setattr(dialogs, "ask_position", lambda *a: ("RWRIST", [-300.0, 100.0, 30.0], "closest"))
    window.actions["position"].trigger()
    text, level = window.message_bar.last_message
    assert level == "error" and "too far" in text
    assert s.pose == before


def test_do_com_applies_a_menu_command_as_one_undo_step(window, monkeypatch):
    need(window, "do_com")
    s = window.session
    before = s.pose.copy()
    monkeypatch.setattr(dialogs, "ask_command", lambda *a: "STEP-RIGHT")
    window.actions["do_com"].trigger()
    assert s.pose != before and window.undo_stack.count() == 1
    window.undo_stack.undo()
    assert s.pose == before


def test_do_com_on_a_capture_says_no_command_applies_instead_of_an_empty_list(window, monkeypatch):
    assert window.open_path(ROOT / "tests" / "io" / "data" / "bvh" / "hips_below_still_root.bvh")
    steps = window.undo_stack.count()
    monkeypatch.setattr(dialogs, "ask_command", lambda *a: pytest.fail("offered an empty list"))
    said = []
    monkeypatch.setattr(window, "say", lambda text, level="info": said.append((text, level)))
    need(window, "do_com")
    window.actions["do_com"].trigger()
    assert any("commands skipped: they name joints this figure does not have" in t for t, _ in said)
    assert said[-1][1] == "warning" and "no menu command applies to this figure" in said[-1][0]
    assert window.undo_stack.count() == steps


def test_define_com_records_then_do_com_replays(window, monkeypatch):
    need(window, "define_com")
    s = window.session
    window.actions["define_com"].trigger()  # start recording
    assert window.recording_panel.active
    editor = window.panel.joint_editor
    editor.joint_box.setCurrentIndex(s.skeleton.joint_index("RELBOW"))
    editor._start_gesture(0)  # a slider drag: recorded once
    for v in (100, 200, 300):
        editor.sliders[0].setValue(v)
    editor._end_gesture(0)
    window.panel.translate_editor.spins[2].setValue(5.0)
    after = s.pose.copy()
    monkeypatch.setattr(dialogs, "ask_text", lambda *a, **k: "MY-MOVE")
    window.actions["define_com"].trigger()  # DONE
    assert not window.recording_panel.active
    lib = window.menu_commands.library()
    assert "MY-MOVE" in lib and len(lib.get("MY-MOVE").operations) == 2
    assert lib.user_path.exists()
    window.actions["init_frame"].trigger()
    monkeypatch.setattr(dialogs, "ask_command", lambda *a: "MY-MOVE")
    window.actions["do_com"].trigger()
    assert np.allclose(s.pose.angles, after.angles) and np.allclose(s.pose.root, after.root)
    monkeypatch.setattr(dialogs, "ask_item", lambda *a: "MY-MOVE")
    monkeypatch.setattr(dialogs, "confirm", lambda *a: True)
    window.actions["del_com"].trigger()
    assert "MY-MOVE" not in lib


def test_a_failed_save_of_the_user_commands_changes_nothing(window, monkeypatch):
    """DEFINE-COM's DONE and DEL-COM write the animator's file; when that fails the library
    stays as the file is, and DONE leaves the recording going so it can be tried again."""
    from aohm.io.atomic import SaveError

    s = window.session
    window.actions["define_com"].trigger()
    window.panel.translate_editor.spins[2].setValue(5.0)
    lib = window.menu_commands.library()
    real_save = lib.save_user

    def failing(*a, **k):
        raise SaveError("disk full")

    monkeypatch.setattr(lib, "save_user", failing)
    monkeypatch.setattr(dialogs, "ask_text", lambda *a, **k: "MY-MOVE")
    window.actions["define_com"].trigger()  # DONE: the save fails
    text, level = window.message_bar.last_message
    assert level == "error" and "disk full" in text
    assert "MY-MOVE" not in lib
    assert window.recording_panel.recording is not None and window.recording_panel.recording.recording
    assert window.actions["define_com"].isChecked()
    assert len(window.recording_panel.recording.operations) == 1
    monkeypatch.setattr(lib, "save_user", real_save)
    window.actions["define_com"].trigger()  # DONE again: saved
    assert "MY-MOVE" in lib and not window.recording_panel.active
    monkeypatch.setattr(lib, "save_user", failing)
    monkeypatch.setattr(dialogs, "ask_item", lambda *a: "MY-MOVE")
    monkeypatch.setattr(dialogs, "confirm", lambda *a: True)
    window.actions["del_com"].trigger()  # DEL-COM: the save fails
    text, level = window.message_bar.last_message
    assert level == "error" and "disk full" in text
    assert "MY-MOVE" in lib and len(lib.get("MY-MOVE").operations) == 1
    assert s.pose.root[2] == 5.0


def test_define_com_cancel_records_nothing(window):
    need(window, "define_com")
    window.actions["define_com"].trigger()
    window.panel.translate_editor.spins[0].setValue(3.0)
    window.recording_panel.dialog.cancel_button.click()
    assert not window.recording_panel.active and not window.actions["define_com"].isChecked()
    assert "MY-MOVE" not in window.menu_commands.library()


def test_change_par_dialog_prev_next_ok(window):
    need(window, "change_par")
    from aohm.ui.menu_commands import ChangeParameterDialog

    command = window.menu_commands.library().get("STEP-RIGHT")
    dlg = ChangeParameterDialog(command, window)
    assert dlg.title.text().count("operation 1 of") == 1
    original = dlg.operations[0].parameters
    dlg.spins[0].setValue(dlg.spins[0].value() + 7.0)
    dlg.next_button.click()
    dlg.prev_button.click()
    assert dlg.spins[0].value() == pytest.approx(original[0] + 7.0)  # Prev / Next keep what was typed
    dlg.finish()
    assert command.changed[0][0] == pytest.approx(original[0] + 7.0)
    command.reset()


def test_walk_plans_a_film_and_undo_brings_the_old_one_back(window, monkeypatch):
    need(window, "walk")
    s = window.session
    monkeypatch.setattr(
        dialogs, "ask_walk", lambda *a: {"steps": 2, "step_length": 50.0, "step_height": 8.0, "cadence": 100.0}
    )
    monkeypatch.setattr(dialogs, "ask_destination", lambda *a, **k: "new")
    window.actions["walk"].trigger()
    assert len(s.film) > 2 and len(s.film.key_numbers) >= 3
    window.undo_stack.undo()
    assert len(s.film) == 1


def test_interpolate_through_the_window(window, monkeypatch):
    need(window, "interpolate")
    assert window.open_path(WAVE)
    monkeypatch.setattr(dialogs, "ask_interpolation", lambda *a: (3, "linear"))
    window.actions["interpolate"].trigger()
    assert len(window.session.film) == 5 + 4 * 3
    assert "17 frames" in window.message_bar.last_message[0]


def test_export_then_import_bvh_keeps_every_joint_position(window, monkeypatch, tmp_path):
    need(window, "export_bvh")
    need(window, "import_bvh")
    s = window.session
    assert window.open_path(WAVE)
    original = s.film.copy()
    out = tmp_path / "wave.bvh"
    monkeypatch.setattr(dialogs, "ask_save_path", lambda *a, **k: str(out))
    window.actions["export_bvh"].trigger()
    assert out.exists()
    text, level = window.message_bar.last_message
    assert "limits" in text  # what BVH drops is said
    assert s.path.name == "wave.film"  # exporting does not rename the film
    monkeypatch.setattr(dialogs, "ask_open_path", lambda *a, **k: str(out))
    monkeypatch.setattr(dialogs, "ask_destination", lambda *a, **k: "new")
    window.actions["import_bvh"].trigger()
    assert s.name == "wave.bvh" and len(s.film) == 5
    a = forward(original.skeleton, original.roots, original.angles).positions
    b = forward(s.skeleton, s.film.roots, s.film.angles).positions
    idx = [s.skeleton.joint_index(n) for n in original.skeleton.names]
    assert np.allclose(a, b[:, idx], atol=1e-6 * original.skeleton.height)
    # the imported capture can be edited like any film, and saved as a self-contained .film
    j = s.skeleton.joint_index("RELBOW")
    free = int(np.flatnonzero(s.skeleton.free[j])[0])
    assert window.rotate(j, free, float(s.pose.angles[j, free]) + 5.0) is not None
    native = tmp_path / "capture.film"
    monkeypatch.setattr(dialogs, "ask_save_path", lambda *a, **k: str(native))
    window.actions["save_film"].trigger()  # no file yet: asks for a name
    from aohm.io.film import load_film

    back = load_film(native)
    assert np.array_equal(back.angles, s.film.angles) and list(back.skeleton.names) == list(s.skeleton.names)
    c = forward(back.skeleton, back.roots, back.angles).positions
    d = forward(s.skeleton, s.film.roots, s.film.angles).positions
    assert np.allclose(c, d, atol=1e-9 * s.skeleton.height)


def test_export_images_writes_a_raster_film(window, monkeypatch, tmp_path):
    need(window, "export_images")
    assert window.open_path(WAVE)
    out = tmp_path / "wave.gif"
    monkeypatch.setattr(playblast, "ask", lambda w, path: playblast.offered(w, str(out)))  # the dialog's offer
    window.actions["export_images"].trigger()
    assert out.exists(), window.message_bar.last_message
    assert "wrote 5 pictures" in window.message_bar.last_message[0]


def test_load_raster_plays_the_pictures(window, monkeypatch, tmp_path, qtbot):
    need(window, "export_images")
    need(window, "load_raster")
    assert window.open_path(WAVE)
    out = tmp_path / "wave.gif"
    monkeypatch.setattr(playblast, "ask", lambda w, path: playblast.offered(w, str(out)))  # the dialog's offer
    window.actions["export_images"].trigger()
    monkeypatch.setattr(dialogs, "ask_open_path", lambda *a, **k: str(out))
    window.actions["load_raster"].trigger()
    player = window.files.raster_player
    assert len(player.raster) == 5 and "5 pictures" in window.message_bar.last_message[0]
    qtbot.waitUntil(lambda: player.index > 0, timeout=5000)  # it plays
    assert not player.picture.pixmap().isNull()
    player.close()


def test_view_actions_reach_the_canvas(window, monkeypatch):
    window.actions["view_front"].trigger()
    assert window.canvas.views.layout == "front"
    window.actions["set_view"].trigger()
    assert window.canvas.views.layout == "quad"
    window.actions["perspective"].trigger()
    assert window.canvas.views.perspective
    window.actions["inv_pers"].trigger()
    assert not window.canvas.views.perspective
    window.actions["onion"].trigger()
    assert window.canvas.scene.onion
    window.session.select("RWRIST")
    window.actions["show_path"].trigger()
    assert window.canvas.scene.path_joint == window.session.skeleton.joint_index("RWRIST")
    window.session.select("LANKLE")
    assert window.canvas.scene.path_joint == window.session.skeleton.joint_index("LANKLE")
    monkeypatch.setattr(dialogs, "ask_float", lambda *a, **k: 50.0)
    window.actions["scale"].trigger()
    assert window.canvas.views.scale_percent == 50.0
    monkeypatch.setattr(dialogs, "ask_float", lambda *a, **k: 1.0)
    window.actions["scale"].trigger()  # 0.5 %: refused, not clamped in silence
    text, level = window.message_bar.last_message
    assert level == "error" and "SCALE" in text and window.canvas.views.scale_percent == 50.0


def test_opening_a_bvh_shows_its_import_notes(window):
    """LOAD-FILM / a drop / `aohm gui x.bvh` of a capture say what the import could not keep."""
    path = ROOT / "tests" / "io" / "data" / "bvh" / "two_roots.bvh"
    assert window.open_path(path)
    text, level = window.message_bar.last_message
    assert text.startswith("imported two_roots.bvh") and "2 ROOTs" in text and level == "warning"


def test_joint_info_follows_a_film_on_another_figure(window):
    """INFO stays open while a BVH capture (its own skeleton) is opened: the joint list is the
    new figure's and the window shows its parameters, no error from a stale joint."""
    s = window.session
    s.select("RWRIST")
    window.actions["info"].trigger()
    dlg = window.frames.info_dialog
    assert dlg.joint_box.currentText() == "RWRIST"
    assert window.open_path(ROOT / "tests" / "io" / "data" / "bvh" / "nonroot_position.bvh")
    names = list(s.skeleton.names)
    assert [dlg.joint_box.itemText(i) for i in range(dlg.joint_box.count())] == names
    assert names[dlg.joint_box.currentIndex()] in dlg.text.text()
    window.undo_stack.undo()  # back to the default figure
    assert dlg.joint_box.count() == len(s.skeleton) == 18
    dlg.accept()
