"""The curve editor: several channels at once (the selected joint's ticked for you), click to go
to a frame, dragging a key's value is one undo step on the window's stack with the value shown
under the pointer, stopping at the joint's limits; fit all and frame selected; the tangent
buttons, a free key's handle and the ease handles are undoable edits after which the film
settles; long films decimated."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QEvent, QPointF, Qt  # noqa: E402
from PySide6.QtGui import QMouseEvent  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from aohm.interp import live  # noqa: E402
from aohm.model.gaps import TANGENTS  # noqa: E402
from aohm.model.pose import joint_limit_mask, limit_mask  # noqa: E402
from aohm.ui.curve_channels import ChannelId  # noqa: E402
from aohm.ui.curve_drawing import column_extremes, column_spans, polyline, span_image  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WAVE = ROOT / "films" / "wave.film"
WALK = ROOT / "films" / "walk.film"


def shown(w, film=WAVE):
    w.curve_dock.show()
    w.resizeDocks([w.curve_dock], [360], Qt.Vertical)
    QApplication.processEvents()
    return w


@pytest.fixture
def window(open_window):
    w = shown(open_window(film=WAVE))
    w.session.select(w.session.skeleton.index["RSHOULDER"])
    QApplication.processEvents()
    return w


@pytest.fixture
def walk(open_window):
    return shown(open_window(film=WALK))


def mouse(widget, kind, x, y, buttons=Qt.LeftButton, button=Qt.LeftButton):
    pos = QPointF(x, y)
    ev = QMouseEvent(
        kind, pos, widget.mapToGlobal(pos), button if kind != QEvent.MouseMove else Qt.NoButton, buttons, Qt.NoModifier
    )
    QApplication.sendEvent(widget, ev)


def only(view, cid):
    view.set_channels([cid])
    view.grab()
    return view._channel_map()[cid]


def key_point(view, cid, frame):
    ch = view._channel_map()[cid]
    return float(view.x_of(frame)), float(view.y_of(ch.values[frame - 1]))


def test_several_channels_at_once_and_the_selected_joints_are_ticked(window):
    view = window.curve_dock.view
    labels = [c.label for c in view.channels()]
    assert labels == ["body x", "body y", "body z", "RSHOULDER θ", "RSHOULDER φ", "RSHOULDER ψ"]
    window.session.select(window.session.skeleton.index["RELBOW"])  # flexion + twist: no φ
    labels = [c.label for c in view.channels()]
    assert labels == ["body x", "body y", "body z", "RELBOW θ", "RELBOW ψ"]  # the shoulder's went with it


def test_a_channel_ticked_by_hand_stays_when_the_selection_moves(window):
    dock = window.curve_dock
    lst = dock.channel_list
    item = next(lst.item(i) for i in range(lst.count()) if lst.item(i).text() == "LKNEE θ")
    item.setCheckState(Qt.Checked)
    window.session.select(window.session.skeleton.index["RELBOW"])
    assert "LKNEE θ" in [c.label for c in dock.view.channels()]


def test_click_goes_to_a_frame_and_is_no_edit(window):
    view = window.curve_dock.view
    view.grab()
    x = float(view.x_of(4))
    y = view._plot().top() + 3
    mouse(view, QEvent.MouseButtonPress, x, y)
    mouse(view, QEvent.MouseButtonRelease, x, y, Qt.NoButton)
    assert window.session.current == 4
    assert window.undo_stack.count() == 0


def test_dragging_a_key_is_one_undo_step_and_shows_the_value_under_the_pointer(window):
    s = window.session
    view = window.curve_dock.view
    j = s.skeleton.index["RSHOULDER"]
    cid = ChannelId(j, 2)
    only(view, cid)
    before = s.film.angles.copy()
    x, y = key_point(view, cid, 2)
    mouse(view, QEvent.MouseButtonPress, x, y)
    assert s.current == 2 and view.selected_key == (cid, 1)
    seen = []
    for dy in (-4, -8, -12):
        mouse(view, QEvent.MouseMove, x, y + dy)
        seen.append(view.readout)
        # the readout is the value the key now has, and the value under the pointer
        assert f"{s.film.angles[1, j, 2]:.2f}°" in view.readout and "frame 2" in view.readout
        assert s.film.angles[1, j, 2] == pytest.approx(view.value_at(y + dy), abs=1e-6)
    assert len(set(seen)) == 3 and seen[0].startswith("RSHOULDER ψ")
    mouse(view, QEvent.MouseButtonRelease, x, y - 12, Qt.NoButton)
    assert view.readout == ""
    assert window.undo_stack.count() == 1
    window.undo_stack.undo()
    assert np.array_equal(s.film.angles, before)


def test_dragging_past_a_limit_stops_at_it_with_the_sliders_message(window):
    s = window.session
    view = window.curve_dock.view
    j = s.skeleton.index["RSHOULDER"]
    said = []
    s.events.message.connect(lambda text, level: said.append(text))
    cid = ChannelId(j, 2)
    only(view, cid)
    view.view = (1.0, 5.0, -200.0, 200.0)  # room to drag past the limit (ψ is 0 at every key)
    x, y = key_point(view, cid, 2)
    mouse(view, QEvent.MouseButtonPress, x, y)
    mouse(view, QEvent.MouseMove, x, y - 2000)  # far above the ψ limit: the drag stops at 70°, not past
    # the circle's seam at the other end
    mouse(view, QEvent.MouseButtonRelease, x, y - 2000, Qt.NoButton)
    assert s.film.angles[1, j, 2] == pytest.approx(s.skeleton.limits[j].psi.hi, abs=1e-6)
    assert any("allowed" in t for t in said)
    cid = ChannelId(j, 0)  # θ under the shoulder's limit polygon
    only(view, cid)
    view.view = (1.0, 5.0, -200.0, 400.0)
    x, y = key_point(view, cid, 3)
    mouse(view, QEvent.MouseButtonPress, x, y)
    mouse(view, QEvent.MouseMove, x, y - 2000)
    mouse(view, QEvent.MouseButtonRelease, x, y - 2000, Qt.NoButton)
    assert limit_mask(s.skeleton, s.film.angles).all()
    past = s.film.angles[2, j].copy()
    past[0] += 0.01  # it went up to the boundary, not short of it
    assert s.film.angles[2, j, 0] > 71.6 and not joint_limit_mask(s.skeleton, j, past[None])[0]
    assert window.undo_stack.count() == 2  # the window's one history holds both drags


def test_phi_is_drawn_without_jumps(window):
    s = window.session
    j = s.skeleton.index["RSHOULDER"]
    s.film.angles[:, j, 1] = [170.0, 179.0, -179.0, -170.0, 175.0]  # across ±180°
    s.revision += 1
    ch = next(c for c in window.curve_dock.view.channels() if c.label == "RSHOULDER φ")
    assert np.abs(np.diff(ch.values)).max() < 20
    assert np.allclose((ch.values - s.film.angles[:, j, 1]) % 360, 0)


def test_fit_all_shows_every_value_and_frame_selected_zooms_to_the_neighbours(walk):
    s = walk.session
    view = walk.curve_dock.view
    hip = ChannelId(s.skeleton.index["RHIP"], 0)
    view.set_channels([hip, ChannelId(None, 1)])
    view.fit_all()
    f0, f1, v0, v1 = view._view()
    vals = np.concatenate([c.values for c in view.channels()])
    assert f0 <= 1 and f1 >= len(s.film) and v0 < vals.min() and v1 > vals.max()
    keys = s.film.key_numbers
    view.select_key(hip, keys[3] - 1)
    view.frame_selected()
    f0, f1, v0, v1 = view._view()
    assert (f0, f1) == (keys[2], keys[4])
    view.fit_all()
    assert view._view()[:2] == (1.0, float(len(s.film)))


def test_a_tangent_button_is_one_undo_step_and_stepped_holds_until_the_next_key(walk):
    s = walk.session
    dock = walk.curve_dock
    view = dock.view
    cid = ChannelId(None, 1)
    keys = s.film.key_numbers
    k, nxt = keys[2], keys[3]
    view.select_key(cid, k - 1)
    before = {n: v.copy() for n, v in s.film._columns().items()}
    dock.tangent_buttons["stepped"].click()
    assert walk.undo_stack.count() == 1
    assert TANGENTS[s.film.tangent[k - 1]] == "stepped" and dock.tangent_buttons["stepped"].isChecked()
    assert np.array_equal(s.film.roots[k - 1 : nxt - 1], np.repeat(s.film.roots[k - 1][None], nxt - k, 0))
    assert np.array_equal(s.film.angles[k - 1 : nxt - 1], np.repeat(s.film.angles[k - 1][None], nxt - k, 0))
    assert live.disagreement(s.film) is None
    dock.tangent_buttons["linear"].click()
    a, b = s.film.roots[k - 1], s.film.roots[nxt - 1]
    n = nxt - k - 1
    want = a + np.arange(1, n + 1)[:, None] * (b - a) / (n + 1)  # eq. 5
    assert np.allclose(s.film.roots[k : nxt - 1], want, atol=1e-9)
    walk.undo_stack.undo()
    walk.undo_stack.undo()
    assert all(np.array_equal(getattr(s.film, n), v) for n, v in before.items())


def test_the_ease_handles_and_a_free_keys_handle_are_undoable_edits(walk):
    s = walk.session
    view = walk.curve_dock.view
    cid = ChannelId(None, 1)
    only(view, cid)
    keys = s.film.key_numbers
    k, nxt = keys[2], keys[3]
    view.select_key(cid, k - 1)
    view.grab()
    ein_x, eout_x, _ = view.ease_points(k - 1)
    y = view._plot().bottom() - 3
    target = float(view.x_of(k + 0.5 * (nxt - k)))
    mouse(view, QEvent.MouseButtonPress, ein_x, y)
    mouse(view, QEvent.MouseMove, target, y)
    assert "ease in 0.50" in view.readout
    mouse(view, QEvent.MouseButtonRelease, target, y, Qt.NoButton)
    assert s.film.ease[k - 1].tolist() == pytest.approx([0.5, 0.0]) and walk.undo_stack.count() == 1
    walk.curve_dock.tangent_buttons["free"].click()
    view.grab()
    _, _, hout = view.handle_points(view._channel_map()[cid], k - 1)
    mouse(view, QEvent.MouseButtonPress, hout.x(), hout.y())
    key_y = float(view.y_of(view._channel_map()[cid].values[k - 1]))
    mouse(view, QEvent.MouseMove, hout.x(), key_y)  # a level handle: tension 1
    mouse(view, QEvent.MouseButtonRelease, hout.x(), key_y, Qt.NoButton)
    assert s.film.tcb[k - 1, 0] == pytest.approx(1.0) and walk.undo_stack.count() == 3
    assert live.disagreement(s.film) is None
    walk.undo_stack.undo()
    assert s.film.tcb[k - 1, 0] == 0.0


def test_long_films_are_two_points_per_column_and_keep_their_spikes():
    values = np.zeros(10_000)
    values[5_123] = 50.0
    xs, ys = column_extremes(values, 800)
    assert len(xs) <= 1600 and ys.max() == 50.0
    poly = polyline(xs, ys)
    assert poly.size() == len(xs) and poly.at(1).y() == ys[1]


def test_a_long_films_span_is_one_per_column_with_its_spikes():
    from PySide6.QtGui import QColor

    values = np.zeros(10_000)
    values[5_123] = 50.0
    lo, hi = column_spans(values, 800)
    assert len(lo) == 800 and hi.max() == 50.0 and lo.min() == 0.0
    col = int(np.argmax(hi))
    img = span_image(
        np.full(800, 30.0) - np.where(np.arange(800) == col, 20.0, 0.0), np.full(800, 30.0), 40, QColor("#ff0000")
    )
    assert QColor(img.pixel(col, 12)).red() == 255 and QColor.fromRgba(img.pixel(col + 5, 12)).alpha() == 0
    assert QColor(img.pixel(col + 5, 30)).red() == 255


def test_a_curve_of_10000_frames_is_drawn_from_one_point_pair_per_column(open_window):
    from tests.ui.conftest import put_film

    w = open_window()
    put_film(w, 10_000, list(range(1, 10_001, 7)))
    shown(w)
    view = w.curve_dock.view
    view.set_channels([ChannelId(None, 0)])
    pm = view.draw_picture()
    assert pm.width() == view.width()


def test_showing_the_docks_grows_the_window_and_the_views_keep_their_size(open_window, qtbot):
    w = open_window(film=WAVE, size=(760, 240))
    w.move(0, 0)
    QApplication.processEvents()
    room = w.screen().availableGeometry().bottom() - w.frameGeometry().bottom()
    before, height = w.canvas.size(), w.height()
    w.actions["curves"].trigger()
    qtbot.waitUntil(lambda: w.curve_dock.isVisible())
    qtbot.wait(50)
    grown = w.height() - height
    assert grown > 0
    assert grown < room  # the test screen (800×600) has room for the whole strip
    assert abs(w.canvas.height() - before.height()) <= 2 and w.canvas.width() == before.width()
    w.actions["dope_sheet"].trigger()  # a tab of the same strip: nothing more to grow
    qtbot.wait(50)
    assert w.height() == height + grown
    w.actions["dope_sheet"].trigger()
    w.actions["curves"].trigger()
    qtbot.wait(50)
    assert w.height() == height  # hiding the strip gives the height back
