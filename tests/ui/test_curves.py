"""The curve view: its channels, click to go to a frame, dragging a key's value is one
undo step and stays inside the joint's limits, φ unwrapped, long films decimated."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QEvent, QPointF, Qt  # noqa: E402
from PySide6.QtGui import QMouseEvent  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from aohm.model.pose import limit_mask  # noqa: E402
from aohm.ui.curves import column_extremes, polyline  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WAVE = ROOT / "films" / "wave.film"


@pytest.fixture
def window(open_window):
    w = open_window(film=WAVE)
    w.curve_dock.show()
    w.resizeDocks([w.curve_dock], [360], Qt.Vertical)
    w.session.select(w.session.skeleton.index["RSHOULDER"])
    QApplication.processEvents()
    return w


def mouse(widget, kind, x, y, buttons=Qt.LeftButton):
    button = Qt.LeftButton if kind != QEvent.MouseMove else Qt.NoButton
    pos = QPointF(x, y)
    ev = QMouseEvent(kind, pos, widget.mapToGlobal(pos), button, buttons, Qt.NoModifier)
    QApplication.sendEvent(widget, ev)


def lane(view, label_start):
    view.grab()  # paint once: the lanes are laid out
    for ln in view._lanes:
        if ln[0].label.startswith(label_start):
            return ln
    raise AssertionError(f"no lane {label_start}")


def key_point(view, ln, frame):
    ch, top, h, lo, hi = ln
    return float(view.x_of(frame)), top + h - (ch.values[frame - 1] - lo) / (hi - lo) * h


def test_channels_are_the_selected_joints_free_angles_and_the_body(window):
    labels = [c.label for c in window.curve_dock.view.channels()]
    assert labels == ["RSHOULDER θ", "RSHOULDER φ", "RSHOULDER ψ", "body x", "body y", "body z"]
    window.session.select(window.session.skeleton.index["RELBOW"])  # flexion + twist: no φ
    assert [c.label for c in window.curve_dock.view.channels()][:2] == ["RELBOW θ", "RELBOW ψ"]


def test_click_goes_to_a_frame(window):
    view = window.curve_dock.view
    ln = lane(view, "body y")
    x = float(view.x_of(4))
    mouse(view, QEvent.MouseButtonPress, x, ln[1] + ln[2] / 2)
    mouse(view, QEvent.MouseButtonRelease, x, ln[1] + ln[2] / 2, Qt.NoButton)
    assert window.session.current == 4
    assert window.undo_stack.count() == 0  # going somewhere is no edit


def test_dragging_a_key_is_one_undo_step(window):
    s = window.session
    view = window.curve_dock.view
    j = s.skeleton.index["RSHOULDER"]
    ln = lane(view, "RSHOULDER ψ")
    before = s.film.angles.copy()
    x, y = key_point(view, ln, 2)
    mouse(view, QEvent.MouseButtonPress, x, y)
    assert s.current == 2
    for dy in (-4, -8, -12):
        mouse(view, QEvent.MouseMove, x, y + dy)
    mouse(view, QEvent.MouseButtonRelease, x, y - 12, Qt.NoButton)
    ch, top, h, lo, hi = ln
    expected = before[1, j, 2] + 12 / h * (hi - lo)
    assert s.film.angles[1, j, 2] == pytest.approx(expected, abs=1e-6)
    assert window.undo_stack.count() == 1
    window.undo_stack.undo()
    assert np.array_equal(s.film.angles, before)


def test_dragging_past_a_limit_stops_at_it(window):
    s = window.session
    view = window.curve_dock.view
    j = s.skeleton.index["RSHOULDER"]
    ln = lane(view, "RSHOULDER ψ")
    x, y = key_point(view, ln, 2)
    mouse(view, QEvent.MouseButtonPress, x, y)
    mouse(view, QEvent.MouseMove, x, y - 2000)  # far above the ψ limit of 70°
    mouse(view, QEvent.MouseButtonRelease, x, y - 2000, Qt.NoButton)
    assert s.film.angles[1, j, 2] == pytest.approx(s.skeleton.limits[j].psi.hi, abs=1e-6)
    assert limit_mask(s.skeleton, s.film.angles).all()
    # θ under the shoulder's limit polygon: the drag stops on the polygon
    ln = lane(view, "RSHOULDER θ")
    x, y = key_point(view, ln, 3)
    mouse(view, QEvent.MouseButtonPress, x, y)
    mouse(view, QEvent.MouseMove, x, y - 2000)
    mouse(view, QEvent.MouseButtonRelease, x, y - 2000, Qt.NoButton)
    assert limit_mask(s.skeleton, s.film.angles).all()
    assert s.film.angles[2, j, 0] > 90.0  # it went up to the boundary, not nowhere


def test_phi_is_drawn_without_jumps(window):
    s = window.session
    j = s.skeleton.index["RSHOULDER"]
    film = s.film
    film.angles[:, j, 1] = [170.0, 179.0, -179.0, -170.0, 175.0]  # across ±180°
    ch = next(c for c in window.curve_dock.view.channels() if c.label == "RSHOULDER φ")
    assert np.abs(np.diff(ch.values)).max() < 20
    assert np.allclose((ch.values - film.angles[:, j, 1]) % 360, 0)


def test_long_films_are_two_points_per_column_and_keep_their_spikes():
    values = np.zeros(10_000)
    values[5_123] = 50.0
    xs, ys = column_extremes(values, 800)
    assert len(xs) <= 1600 and ys.max() == 50.0
    poly = polyline(xs, ys)
    assert poly.size() == len(xs) and poly.at(1).y() == ys[1]


def test_dragging_an_unwrapped_phi_key_follows_the_pointer(window):
    s = window.session
    view = window.curve_dock.view
    j = s.skeleton.index["RSHOULDER"]
    ln = lane(view, "RSHOULDER φ")
    x, y = key_point(view, ln, 4)
    before = s.film.angles[3, j, 1]
    mouse(view, QEvent.MouseButtonPress, x, y)
    for dy in (3, 6, 9):
        mouse(view, QEvent.MouseMove, x, y + dy)
    mouse(view, QEvent.MouseButtonRelease, x, y + 9, Qt.NoButton)
    ch, top, h, lo, hi = ln
    assert s.film.angles[3, j, 1] == pytest.approx(before - 9 / h * (hi - lo), abs=1e-6)
    assert window.undo_stack.count() == 1


def test_a_long_films_lane_is_one_span_per_column_with_its_spikes():
    from PySide6.QtGui import QColor

    from aohm.ui.curves import column_spans, span_image

    values = np.zeros(10_000)
    values[5_123] = 50.0
    lo, hi = column_spans(values, 800)
    assert len(lo) == 800 and hi.max() == 50.0 and lo.min() == 0.0
    col = int(np.argmax(hi))
    img = span_image(np.full(800, 30.0) - np.where(np.arange(800) == col, 20.0, 0.0), np.full(800, 30.0), 40,
                     QColor("#ff0000"))
    assert QColor(img.pixel(col, 12)).red() == 255 and QColor.fromRgba(img.pixel(col + 5, 12)).alpha() == 0
    assert QColor(img.pixel(col + 5, 30)).red() == 255
