"""The timeline for real work: zoom and pan, a density strip for dense
keys, Ctrl+drag keys to retime them (one undo step), a selected range for DELETE / COPY /
INTER-POL, and marked (flagged) frames."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from ui.conftest import put_film  # noqa: E402

from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from PySide6.QtCore import QPoint, QPointF, Qt  # noqa: E402
from PySide6.QtGui import QColor, QWheelEvent  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from aohm.ui import dialogs  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def window(open_window):
    return open_window(size=(1400, 900))


def wheel(widget, x, steps, modifiers=Qt.NoModifier):
    pos = QPointF(x, widget.height() / 2)
    ev = QWheelEvent(
        pos,
        widget.mapToGlobal(pos),
        QPoint(0, 0),
        QPoint(0, 120 * steps),
        Qt.NoButton,
        modifiers,
        Qt.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(widget, ev)


def test_the_wheel_zooms_about_the_pointer_shift_wheel_pans_double_click_shows_all(window):
    put_film(window, 400, [1, 100, 200, 400])
    strip = window.timeline.strip
    x = strip.x_of(200)
    wheel(strip, x, 4)
    v0, v1 = strip.view
    assert v1 - v0 < 400 / 2
    assert strip.frame_at(x) == 200  # the frame under the pointer stays there
    wheel(strip, x, -1, Qt.ShiftModifier)
    assert strip.view[0] > v0  # panned later
    QTest.mouseDClick(strip, Qt.LeftButton, Qt.NoModifier, QPoint(20, 10))
    assert strip.view == (0.0, 400.0)


def test_dense_keys_become_a_density_strip_of_at_most_one_mark_per_pixel_column(window, qtbot):
    put_film(window, 5000, list(range(1, 5001)))
    strip = window.timeline.strip
    strip.repaint()
    assert 0 < strip.marks_drawn <= strip.width()
    wheel(strip, strip.width() / 2, 30)  # zoomed in far enough: diamonds again
    strip.repaint()
    v0, v1 = strip.view
    assert strip.cell() >= 4 and strip.marks_drawn == pytest.approx(v1 - v0, abs=2)


def test_dragging_a_key_retimes_it_as_one_undo_step(window):
    put_film(window, 60, [1, 20, 40, 60])
    strip = window.timeline.strip
    s = window.session
    pose20 = s.film.angles[19].copy(), s.film.roots[19].copy()
    y = strip.height() // 2
    QTest.mousePress(strip, Qt.LeftButton, Qt.ControlModifier, QPoint(int(strip.x_of(20)), y))
    QTest.mouseMove(strip, QPoint(int(strip.x_of(27)), y))
    QTest.mouseRelease(strip, Qt.LeftButton, Qt.ControlModifier, QPoint(int(strip.x_of(27)), y))
    assert s.film.key_numbers == [1, 27, 40, 60] and len(s.film) == 60
    assert np.array_equal(s.film.roots[26], pose20[1])
    assert window.undo_stack.count() == 1 and "move key-frame 20 later by 7 frames" in window.undo_stack.text(0)
    window.actions["undo"].trigger()
    assert s.film.key_numbers == [1, 20, 40, 60]


def test_a_selected_range_moves_its_keys_together_and_feeds_delete(window, monkeypatch):
    put_film(window, 60, [1, 20, 25, 40, 60])
    strip = window.timeline.strip
    s = window.session
    y = strip.height() // 2
    QTest.mousePress(strip, Qt.LeftButton, Qt.ShiftModifier, QPoint(int(strip.x_of(18)), y))
    QTest.mouseMove(strip, QPoint(int(strip.x_of(30)), y))
    QTest.mouseRelease(strip, Qt.LeftButton, Qt.ShiftModifier, QPoint(int(strip.x_of(30)), y))
    assert window.timeline.selection == (18, 30)
    QTest.mousePress(strip, Qt.LeftButton, Qt.ControlModifier, QPoint(int(strip.x_of(25)), y))
    QTest.mouseMove(strip, QPoint(int(strip.x_of(22)), y))
    QTest.mouseRelease(strip, Qt.LeftButton, Qt.ControlModifier, QPoint(int(strip.x_of(22)), y))
    assert s.film.key_numbers == [1, 17, 22, 40, 60]
    assert window.timeline.selection == (15, 27) and window.undo_stack.count() == 1
    asked = []
    monkeypatch.setattr(
        dialogs, "ask_two_frames", lambda parent, title, a_label, b_label, a, b, *rest: asked.append((a, b)) or None
    )
    window.actions["delete_frame"].trigger()
    assert asked == [(15, 27)]


def test_inter_pol_on_a_selected_range_leaves_the_rest_alone(window, monkeypatch):
    put_film(window, 30, [1, 5, 10, 30])
    s = window.session
    before = s.film.copy()
    window.timeline.strip.set_selection(1, 10)
    monkeypatch.setattr(dialogs, "ask_interpolation", lambda parent, modes: (9, "linear"))
    window.actions["interpolate"].trigger()
    assert s.film.key_numbers == [1, 11, 21, 41]
    assert np.array_equal(s.film.roots[20:], before.roots[9:])


def test_flagged_frames_are_marked_red_under_the_line(window):
    put_film(window, 100, [1, 100])
    strip = window.timeline.strip
    window.timeline.set_flagged([30, 31, 70])
    strip.repaint()
    img = strip.grab().toImage()
    x = int(strip.x_of(70))
    red = [QColor(img.pixel(xx, strip.height() - 4)) for xx in range(x - 1, x + 2)]
    assert any(c.red() > 200 and c.green() < 120 for c in red)
    far = QColor(img.pixel(int(strip.x_of(50)), strip.height() - 4))
    assert not (far.red() > 200 and far.green() < 120)


@given(st.floats(min_value=0.5, max_value=1000.0))
def test_playback_ticks_at_least_once_a_frame_and_not_much_faster(fps):
    from aohm.ui.playback import tick_interval

    ms = tick_interval(fps)
    frame = 1000.0 / fps
    assert ms <= frame + 1e-6 and isinstance(ms, int)
    assert ms > frame - 1 or ms == 1


def _screen(widget, qtbot):
    from PySide6.QtGui import QImage

    qtbot.wait(40)
    img = widget.screen().grabWindow(widget.winId()).toImage().convertToFormat(QImage.Format.Format_RGB32)
    rows = np.frombuffer(img.constBits(), np.uint8, count=img.bytesPerLine() * img.height())
    return rows.reshape(img.height(), -1)[:, : 4 * img.width()].copy()


def test_stepping_repaints_the_old_and_new_current_marks_and_leaves_no_stale_mark(qtbot):
    from aohm.ui.frame_strip import FrameStrip

    strip = FrameStrip()
    qtbot.addWidget(strip)
    strip.resize(500, 34)
    strip.show()
    qtbot.waitExposed(strip)
    strip.set_state(400, [1, 50, 200, 400], 10)
    _screen(strip, qtbot)
    repainted = []
    real = strip.update
    strip.update = lambda *a: repainted.append(a) or real(*a)
    for n in (11, 12, 90, 91):
        strip.set_current(n)
    stepped = _screen(strip, qtbot)
    assert repainted and all(len(a) == 1 and a[0].width() < 30 for a in repainted)  # marks only
    strip.update = real
    strip.update()  # the whole strip drawn afresh shows the same
    assert np.array_equal(stepped, _screen(strip, qtbot))
