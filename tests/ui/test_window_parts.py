"""The window split into its parts: every menu function still reaches its part, and a
walk through each part (files, frames, film, views, positioning, menu commands, DEFINE-COM)
does what the animator asked, by clicks on the menus and the panel."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import Qt  # noqa: E402
from PySide6.QtWidgets import QToolButton  # noqa: E402

from aohm.io.film import load_film  # noqa: E402
from aohm.ui import autosave, dialogs, playblast  # noqa: E402

WAVE = Path(__file__).resolve().parents[2] / "films" / "wave.film"


class Errors(logging.Handler):
    def __init__(self):
        super().__init__(logging.ERROR)
        self.records: list[str] = []

    def emit(self, record):
        self.records.append(record.getMessage())


@pytest.fixture
def errors():
    handler = Errors()
    logging.getLogger().addHandler(handler)
    yield handler.records
    logging.getLogger().removeHandler(handler)


@pytest.fixture
def cancelled(monkeypatch):
    """Every question the window asks is answered Cancel."""
    for name in (
        "ask_int",
        "ask_float",
        "ask_item",
        "ask_command",
        "ask_text",
        "ask_two_frames",
        "ask_interpolation",
        "ask_walk",
        "ask_figure",
        "ask_open_path",
        "ask_save_path",
        "ask_position",
        "ask_destination",
        "ask_units",
    ):
        monkeypatch.setattr(dialogs, name, lambda *a, **k: None)
    monkeypatch.setattr(dialogs, "confirm", lambda *a, **k: False)
    monkeypatch.setattr(dialogs, "show_text", lambda *a, **k: None)
    monkeypatch.setattr(dialogs, "ask_save_changes", lambda *a, **k: "cancel")
    monkeypatch.setattr(autosave, "ask_overwrite_changed", lambda *a, **k: False)
    monkeypatch.setattr(playblast, "ask", lambda *a, **k: None)


def menu_actions(window):
    out = []

    def walk(menu):
        for a in menu.actions():
            if a.menu() is not None:
                walk(a.menu())
            elif not a.isSeparator() and a.text():
                out.append(a)

    walk(window.menuBar())
    return out


def test_every_menu_function_reaches_its_part(open_window, cancelled, errors, monkeypatch, tmp_path):
    """Each menu entry triggered (and a checkable one triggered back), every question cancelled:
    none ends in an internal error, so no action lost its function in the split."""
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    window = open_window(film=WAVE)
    said = []
    window.session.events.message.connect(lambda text, level: said.append((text, level)))
    actions = [a for a in menu_actions(window) if a.text() != "QUIT"]
    assert len(actions) >= 50
    for a in actions:
        if not a.isEnabled():
            continue
        a.trigger()
        if a.isCheckable() and a.isChecked():
            a.trigger()
        if window.recording_panel.dialog is not None:
            window.recording_panel.dialog.cancel_button.click()
    internal = [t for t, level in said if "internal error" in t]
    assert not internal and not errors, internal or errors
    assert window.isVisible() and len(window.session.film) >= 1


def test_a_walk_through_the_parts(open_window, cancelled, monkeypatch, tmp_path, qtbot):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    window = open_window()
    s, act = window.session, window.actions
    # files: LOAD-FILM through the File menu, then Export BVH
    monkeypatch.setattr(dialogs, "ask_open_path", lambda *a, **k: str(WAVE))
    act["load_film"].trigger()
    assert len(s.film) == len(load_film(WAVE)) and s.name == WAVE.name
    out = tmp_path / "wave.bvh"
    monkeypatch.setattr(dialogs, "ask_save_path", lambda *a, **k: str(out))
    act["export_bvh"].trigger()
    assert out.exists() and out.name in window.message_bar.last_message[0]
    # frames: SAVE-FRAME adds one, LOAD-FRAME goes to one, undo takes the new one back
    n = len(s.film)
    act["save_frame"].trigger()
    assert len(s.film) == n + 1
    monkeypatch.setattr(dialogs, "ask_int", lambda *a, **k: 2)
    act["load_frame"].trigger()
    assert s.current == 2
    act["undo"].trigger()
    assert len(s.film) == n
    # film: the frame rate
    monkeypatch.setattr(dialogs, "ask_float", lambda *a, **k: 12.0)
    act["frame_rate"].trigger()
    assert s.film.fps == 12.0
    # views: one view, SET-VIEW back to all four and again to the last single one
    act["view_side"].trigger()
    assert window.canvas.views.layout == "side"
    act["set_view"].trigger()
    assert window.canvas.views.layout == "quad"
    act["set_view"].trigger()
    assert window.canvas.views.layout == "side" and act["view_side"].isChecked()
    # positioning: the 3-D cursor at the selected joint
    s.select("RWRIST")
    act["cursor"].trigger()
    assert np.allclose(window.canvas.scene.cursor, s.joint_info("RWRIST")["position"])
    act["cursor"].trigger()
    assert window.canvas.scene.cursor is None
    # DEFINE-COM from the panel's button, an edit, DONE on the recording panel; DO-COM replays it
    window.panel.set_mode(window.panel.FRAME)
    button = next(b for b in window.panel.findChildren(QToolButton) if b.defaultAction() is act["define_com"])
    qtbot.mouseClick(button, Qt.LeftButton)
    panel = window.recording_panel
    assert panel.active and panel.dialog.isVisible()
    window.panel.translate_editor.spins[0].setValue(7.0)
    assert "1 operation recorded" in panel.dialog.count.text()
    after = s.pose.copy()
    monkeypatch.setattr(dialogs, "ask_text", lambda *a, **k: "SIDE-STEP")
    panel.dialog.done_button.click()
    assert not panel.active and not act["define_com"].isChecked()
    assert "SIDE-STEP" in window.menu_commands.library()
    act["init_frame"].trigger()
    assert s.pose != after
    monkeypatch.setattr(dialogs, "ask_command", lambda *a, **k: "SIDE-STEP")
    act["do_com"].trigger()
    assert np.array_equal(s.pose.root, after.root)
    # the timeline: ANIMATE plays and stops (its check mark follows the timeline)
    act["animate"].trigger()
    assert window.timeline.clock.timer.isActive() and act["animate"].isChecked()
    window.timeline.set_playing(False)
    assert not act["animate"].isChecked()
    assert window.message_bar.last_message[1] != "error"


def test_closing_with_unsaved_changes_asks_and_can_be_refused(open_window, cancelled, monkeypatch):
    window = open_window()
    window.actions["save_frame"].trigger()
    assert window.session.modified
    assert not window.close() and window.isVisible()  # Cancel: the window stays
    monkeypatch.setattr(dialogs, "ask_save_changes", lambda *a, **k: "discard")
    window.setAttribute(Qt.WA_DeleteOnClose, False)
    assert window.close()
