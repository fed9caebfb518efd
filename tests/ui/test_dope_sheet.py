"""The dope sheet: a summary row of whole-pose keys over one row per joint; keys selected by a
click, Shift+click or a box are moved (drag, G), copied (Ctrl+drag, Shift+D) and scaled (S)
there, each one undo step on the window's history, after which the film agrees with its keys;
Esc puts them back untouched. Only what is in view is drawn, one mark per pixel column."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QEvent, QPoint, QPointF, Qt  # noqa: E402
from PySide6.QtGui import QCursor, QMouseEvent  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from aohm.editor import commands as C  # noqa: E402
from aohm.interp import live  # noqa: E402
from aohm.model.film import Film  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WALK = ROOT / "films" / "walk.film"
CAPTURE = ROOT / "tests" / "data" / "bvh" / "mixamo_55joints.bvh"


@pytest.fixture
def window(open_window):
    w = open_window(film=WALK)
    w.dope_dock.show()
    w.dope_dock.raise_()
    w.resizeDocks([w.dope_dock], [360], Qt.Vertical)
    QApplication.processEvents()
    return w


def mouse(widget, kind, x, y, buttons=Qt.LeftButton, mods=Qt.NoModifier):
    pos = QPointF(x, y)
    button = Qt.LeftButton if kind != QEvent.MouseMove else Qt.NoButton
    QApplication.sendEvent(widget, QMouseEvent(kind, pos, widget.mapToGlobal(pos), button, buttons, mods))


def drag(sheet, a, b, mods=Qt.NoModifier):
    mouse(sheet, QEvent.MouseButtonPress, *a, mods=mods)
    mouse(sheet, QEvent.MouseMove, *b, mods=mods)
    mouse(sheet, QEvent.MouseButtonRelease, *b, Qt.NoButton, mods)


def mark(sheet, frame, joint=None):
    row = 0 if joint is None else joint + 1
    return float(sheet.x_of(frame)), float(sheet.y_of(row))


def columns(film):
    return {n: v.copy() for n, v in film._columns().items()}


def same(film, cols):
    return all(np.array_equal(getattr(film, n), v) for n, v in cols.items())


def test_rows_are_the_whole_keys_then_every_joint(window):
    sheet = window.dope_dock.sheet
    s = window.session
    assert sheet.rows() == 1 + len(s.skeleton)
    frames, rows, kinds = sheet.keys_in_view()
    summary = sorted(frames[rows == 0] + 1)
    assert summary == s.film.key_numbers and (kinds[rows == 0] == 2).all()
    knee = s.skeleton.index["RKNEE"]
    if knee + 1 < sheet.top_row + sheet.visible_rows():
        assert sorted(frames[rows == knee + 1] + 1) == s.film.key_numbers  # its part of each whole key


def test_dragging_a_whole_key_moves_it_as_one_undo_step(window):
    s = window.session
    sheet = window.dope_dock.sheet
    keys = s.film.key_numbers
    k = keys[2]
    before = columns(s.film)
    pose = s.film.load_frame(k)
    a = mark(sheet, k)
    b = (float(sheet.x_of(k + 1)), a[1])
    drag(sheet, a, b)
    assert window.undo_stack.count() == 1
    assert s.film.key_numbers == [*keys[:2], k + 1, *keys[3:]]
    assert s.film.load_frame(k + 1) == pose and sheet.selection == {(k + 1, None)}
    assert live.disagreement(s.film) is None
    window.undo_stack.undo()
    assert same(s.film, before)


def test_ctrl_drag_copies_and_a_box_selects(window):
    s = window.session
    sheet = window.dope_dock.sheet
    keys = s.film.key_numbers
    k, nxt = keys[2], keys[3]
    drag(sheet, mark(sheet, k), (float(sheet.x_of(k + 1)), mark(sheet, k)[1]), Qt.ControlModifier)
    assert s.film.key_numbers == sorted({*keys, k + 1}) and window.undo_stack.count() == 1
    assert s.film.load_frame(k + 1) == s.film.load_frame(k)
    y = mark(sheet, k)[1]
    drag(sheet, (float(sheet.x_of(k - 0.5)), y - 6), (float(sheet.x_of(nxt + 0.5)), y + 6))
    assert sheet.selection == {(k, None), (k + 1, None), (nxt, None)}


def test_scale_about_the_current_frame_with_s_and_esc_cancels(window):
    s = window.session
    sheet = window.dope_dock.sheet
    keys = s.film.key_numbers
    first, second = keys[0], keys[1]
    sheet.selection = {(first, None), (second, None)}
    s.go_to(first)
    sheet.setFocus()
    start = QPoint(int(sheet.x_of(second)), int(sheet.y_of(0)))
    QCursor.setPos(sheet.mapToGlobal(start))
    QTest.keyClick(sheet, Qt.Key_S)
    assert sheet._drag is not None and sheet._drag["mode"] == "scale"
    QTest.keyClick(sheet, Qt.Key_Escape)
    assert window.undo_stack.count() == 0 and s.film.key_numbers == keys
    QCursor.setPos(sheet.mapToGlobal(start))
    QTest.keyClick(sheet, Qt.Key_S)
    far = float(sheet.x_of(first + 2 * (second - first)))
    mouse(sheet, QEvent.MouseMove, far, start.y(), Qt.NoButton)
    assert "scale ×" in sheet.readout
    factor = sheet._drag["factor"]
    mouse(sheet, QEvent.MouseButtonPress, far, start.y())
    want = first + int(np.rint((second - first) * factor))
    assert window.undo_stack.count() == 1
    assert s.film.key_numbers[:2] == [first, want] and want > second


def test_g_moves_a_joints_own_key_and_enter_puts_it_down(window):
    s = window.session
    sheet = window.dope_dock.sheet
    keys = s.film.key_numbers
    elbow = s.skeleton.index["RELBOW"]
    f = keys[1] + 1  # an inbetween: key the elbow there on its own
    s.go_to(f)
    window.push(lambda: C.KeyJoints(s, f, [elbow]))
    assert s.film.joint_keys[f - 1, elbow]
    value = s.film.angles[f - 1, elbow].copy()
    sheet.scroll_to(elbow)
    sheet.grab()
    x, y = mark(sheet, f, elbow)
    mouse(sheet, QEvent.MouseButtonPress, x, y)
    mouse(sheet, QEvent.MouseButtonRelease, x, y, Qt.NoButton)
    assert sheet.selection == {(f, elbow)}
    sheet.setFocus()
    QCursor.setPos(sheet.mapToGlobal(QPoint(int(x), int(y))))
    QTest.keyClick(sheet, Qt.Key_G)
    mouse(sheet, QEvent.MouseMove, float(sheet.x_of(f + 1)), y, Qt.NoButton)
    QTest.keyClick(sheet, Qt.Key_Return)
    assert s.film.joint_keys[f, elbow] and not s.film.joint_keys[f - 1, elbow]
    assert np.array_equal(s.film.angles[f, elbow], value)
    assert live.disagreement(s.film) is None
    window.undo_stack.undo()
    assert s.film.joint_keys[f - 1, elbow] and not s.film.joint_keys[f, elbow]


def test_a_capture_with_a_key_on_every_frame_draws_one_mark_per_column_and_row(open_window):
    from aohm.io.bvh import load_bvh

    cap = load_bvh(CAPTURE)
    long = cap.take(np.arange(2000) % len(cap))
    long = Film(long.skeleton, long.roots, long.angles, np.ones(len(long), bool), shifts=long.shifts)
    w = open_window()
    w.push(lambda: C.ReplaceFilm(w.session, long, "capture"))
    w.dope_dock.show()
    QApplication.processEvents()
    sheet = w.dope_dock.sheet
    assert sheet.rows() == 56
    frames, rows, _ = sheet.keys_in_view()
    assert rows.max() < sheet.top_row + sheet.visible_rows() + 1  # only the rows in view
    xs = np.floor(sheet.x_of(frames + 1)).astype(int)
    drawn = len(np.unique(rows * 100_000 + xs))
    assert drawn <= (sheet.width() - 100) * (rows.max() + 1)
    assert sheet.draw_picture().width() == sheet.width()
