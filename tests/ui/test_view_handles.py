"""Turning joints in the views (under Xvfb): the rotate rings of the selected joint, the
body's move arrows, R and G, Esc; each drag one undo step, stopping at the joint's limits with
the sliders' message."""

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest

from aohm.render import handles as H


@pytest.fixture
def window(open_window):
    w = open_window(size=(1300, 850))
    w.canvas.grab_image()
    if w.canvas.gl_error:
        pytest.skip(w.canvas.gl_error)
    return w


def _shown(w, joint):
    """Select ``joint`` and draw: its handles are placed."""
    w.session.select(w.session.skeleton.joint_index(joint))
    w.canvas.grab_image()
    return w.session.selected


def _port(c, view):
    wd, ht = c._device_size()
    return dict(c.views.viewports(wd, ht))[view]


def _widget(c, xy):
    r = c.devicePixelRatioF()
    return QPoint(int(round(xy[0] / r)), int(round(xy[1] / r)))


def _ring(c, j, dof):
    return next(h for h in c.handles if h.kind == "ring" and h.joint == j and h.index == dof)


def _grab_and_direction(c, h, view):
    """A pixel on the ring (where it is widest in the view) and the screen direction that
    turns its degree of freedom up."""
    vp = _port(c, view)
    proj = c._projector(view, vp)
    pts = H.ring_points(h)
    px = proj(pts)
    k = int(np.argmax(np.hypot(*(px - proj(h.centre)).T)))
    grabbed = pts[k]
    tangent = np.cross(h.axis, grabbed - h.centre)
    a, b = proj(np.stack([grabbed, grabbed + 1e-3 * tangent]))
    t = (b - a) / np.linalg.norm(b - a)
    if H.ring_turn(h, proj, grabbed, 10 * t) < 0:
        t = -t
    return px[k], t


def _hover(c, xy):
    """A mouse move with no button held, straight to the canvas (QTest.mouseMove without a
    button goes through the window system, which places it in the window, not the widget)."""
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QMouseEvent, QPointingDevice

    p = QPointF(_widget(c, xy))
    event = QMouseEvent(
        QMouseEvent.Type.MouseMove,
        p,
        c.mapToGlobal(p),
        Qt.NoButton,
        Qt.NoButton,
        Qt.NoModifier,
        QPointingDevice.primaryPointingDevice(),
    )
    c.mouseMoveEvent(event)


def _drag(c, qtbot, start, moves, release=True):
    QTest.mousePress(c, Qt.LeftButton, Qt.NoModifier, _widget(c, start))
    for xy in moves:
        QTest.mouseMove(c, _widget(c, xy))
        qtbot.wait(5)
    if release:
        QTest.mouseRelease(c, Qt.LeftButton, Qt.NoModifier, _widget(c, moves[-1]))


def test_the_selected_joint_shows_one_ring_per_degree_of_freedom_and_the_body_its_arrows(window):
    c, sk = window.canvas, window.session.skeleton
    for name in ("LKNEE", "THROAT", "RSHOULDER"):
        j = _shown(window, name)
        assert sorted(h.index for h in c.handles if h.kind == "ring") == list(np.flatnonzero(sk.free[j]))
        assert all(h.joint == j for h in c.handles)
        assert not [h for h in c.handles if h.kind == "arrow"]
    _shown(window, "WAIST")
    assert sorted(h.index for h in c.handles if h.kind == "arrow") == [0, 1, 2]
    window.actions["handles"].trigger()  # View → Handles off
    c.grab_image()
    assert c.handles == [] and c.scene.handles is None


def test_the_rings_are_drawn_and_the_picture_matches_a_full_redraw(window):
    from aohm.render.offscreen import OffscreenRenderer

    c = window.canvas
    before = c.grab_image()
    _shown(window, "LKNEE")
    after = c.grab_image()
    assert (np.abs(after.astype(int) - before.astype(int)).sum(-1) > 60).sum() > 200  # the rings
    w, h = c._device_size()
    off = OffscreenRenderer(w, h, ctx=c._ctx)
    try:
        assert np.array_equal(after, off.render(c.scene, c.views))
    finally:
        off.release()


def test_a_ring_drag_turns_only_its_own_degree_of_freedom_and_stops_at_the_limit(window, qtbot):
    c, s = window.canvas, window.session
    j = _shown(window, "LKNEE")
    before = s.pose.copy()
    h = _ring(c, j, 0)  # flexion, 0–140°
    start, t = _grab_and_direction(c, h, "side")  # the hinge faces the SIDE view
    # a little way first: θ alone turns, by about as much as the pointer moved round the ring
    _drag(c, qtbot, start, [start + t * k for k in range(2, 22, 2)], release=False)
    mid = s.pose.copy()
    turned = mid.angles - before.angles
    assert turned[j, 0] > 5.0
    turned[j, 0] = 0.0
    assert np.all(turned == 0.0)  # no other joint, no other degree of freedom
    # then far on: it stops at 140°, with the message the sliders give
    far = [start + t * k for k in range(20, 400, 20)]
    for xy in far:
        QTest.mouseMove(c, _widget(c, xy))
        qtbot.wait(5)
    QTest.mouseRelease(c, Qt.LeftButton, Qt.NoModifier, _widget(c, far[-1]))
    assert s.pose.angles[j, 0] == pytest.approx(140.0, abs=1e-4)
    rest = s.pose.angles - before.angles
    rest[j, 0] = 0.0
    assert np.all(rest == 0.0)
    text, level = window.message_bar.last_message
    assert level == "warning" and text.startswith("LKNEE θ stops at 140° here: allowed 0–140°")
    # the slider's own refusal reads the same
    window.panel.joint_editor.joint_box.setCurrentIndex(j)
    window.rotate(j, 0, 170.0)
    assert window.message_bar.last_message[0].split(" (")[0] == text.split(" (")[0]
    # one undo step, and the live film settled (nothing stale)
    assert window.undo_stack.count() == 1 and s.film.stale is None and not s.gesture_open
    window.undo_stack.undo()
    assert np.array_equal(s.pose.angles, before.angles)


def test_esc_during_a_ring_drag_puts_the_joint_back_and_leaves_no_undo_step(window, qtbot):
    c, s = window.canvas, window.session
    j = _shown(window, "RELBOW")
    before = s.pose.copy()
    start, t = _grab_and_direction(c, _ring(c, j, 0), "side")
    _drag(c, qtbot, start, [start + t * k for k in range(3, 40, 3)], release=False)
    assert s.pose.angles[j, 0] > before.angles[j, 0] + 3
    QTest.keyClick(c, Qt.Key_Escape)
    QTest.mouseRelease(c, Qt.LeftButton, Qt.NoModifier, _widget(c, start + 39 * t))
    assert np.array_equal(s.pose.angles, before.angles) and np.array_equal(s.pose.root, before.root)
    assert window.undo_stack.count() == 0 and not window.undo_stack.canRedo()
    assert not s.gesture_open


def test_r_turns_the_selected_joint_with_the_pointer_and_esc_puts_it_back(window, qtbot):
    c, s = window.canvas, window.session
    j = _shown(window, "RKNEE")
    before = s.pose.copy()
    vp = _port(c, "side")
    centre = c.views.cameras["side"].project(s.posed().positions[j], vp)
    at = centre + np.array([60.0, 0.0])
    _hover(c, at)
    c.setFocus()
    window.actions["turn_modal"].trigger()  # R
    assert c._drag is not None and c._drag["mode"] == "rotate" and c._drag["dof"] == 0  # the hinge faces SIDE
    for a in np.radians(np.arange(5, 50, 5)):
        _hover(c, centre + 60 * np.array([np.cos(a), np.sin(a)]))
        qtbot.wait(5)
    QTest.keyClick(c, Qt.Key_Escape)
    assert np.array_equal(s.pose.angles, before.angles) and window.undo_stack.count() == 0
    # again, kept with a click: one undo step, θ alone changed
    _hover(c, at)
    window.actions["turn_modal"].trigger()
    # counter-clockwise on screen (y runs down) turns about the axis toward the eye: the way
    # that bends the knee (θ up from 0) is the one whose axis points at the eye
    way = -1.0 if c._drag["sign"] > 0 else 1.0
    for a in np.radians(np.arange(5, 50, 5)):
        _hover(c, centre + 60 * np.array([np.cos(a), way * np.sin(a)]))
        qtbot.wait(5)
    QTest.mouseClick(
        c, Qt.LeftButton, Qt.NoModifier, _widget(c, centre + 60 * np.array([np.cos(0.8), way * np.sin(0.8)]))
    )
    changed = s.pose.angles != before.angles
    assert changed[j, 0] and changed.sum() == 1
    # a hinge turns as far as the pointer went round it to the click: 0.8 rad (pixels are whole)
    assert s.pose.angles[j, 0] - before.angles[j, 0] == pytest.approx(np.degrees(0.8), abs=1.0)
    assert window.undo_stack.count() == 1 and c._drag is None


def test_an_arrow_and_g_move_the_body_one_undo_step_each(window, qtbot):
    c, s = window.canvas, window.session
    _shown(window, "WAIST")
    before = s.pose.copy()
    arrow = next(h for h in c.handles if h.kind == "arrow" and h.index == 0)
    vp = _port(c, "front")
    proj = c._projector("front", vp)
    a, b = proj(np.stack([arrow.centre + 0.7 * arrow.size * arrow.axis, arrow.centre + arrow.size * arrow.axis]))
    step = (b - a) / np.linalg.norm(b - a)
    _drag(c, qtbot, a, [a + step * k for k in range(5, 45, 5)])
    moved = s.pose.root - before.root
    assert moved[0] > 5.0 and moved[1] == 0.0 and moved[2] == 0.0
    assert np.array_equal(s.pose.angles, before.angles)
    assert window.undo_stack.count() == 1
    # G, held to Y: the body goes up as the pointer does, nothing else moves
    mid = s.pose.copy()
    centre = proj(s.posed().positions[0])
    _hover(c, centre + [30.0, 0.0])
    window.actions["move_modal"].trigger()
    QTest.keyClick(c, Qt.Key_Y)
    for k in range(1, 8):
        _hover(c, centre + [30.0 + 3 * k, -6.0 * k])
        qtbot.wait(5)
    QTest.keyClick(c, Qt.Key_Return)
    up = s.pose.root - mid.root
    assert up[1] > 5.0 and up[0] == 0.0 and up[2] == 0.0
    assert window.undo_stack.count() == 2


def test_esc_during_a_joint_drag_puts_the_limb_back(window, qtbot):
    c, s = window.canvas, window.session
    j = s.skeleton.joint_index("RWRIST")
    vp = _port(c, "front")
    start = c.views.cameras["front"].project(s.posed().positions[j], vp)
    before = s.pose.copy()
    _drag(c, qtbot, start, [start + [3.0 * k, -4.0 * k] for k in range(1, 12)], release=False)
    assert not np.array_equal(s.pose.angles, before.angles)  # the arm followed
    QTest.keyClick(c, Qt.Key_Escape)
    QTest.mouseRelease(c, Qt.LeftButton, Qt.NoModifier, _widget(c, start + [33.0, -44.0]))
    assert np.array_equal(s.pose.angles, before.angles) and np.array_equal(s.pose.root, before.root)
    assert window.undo_stack.count() == 0 and c.scene.swivel is None and not s.gesture_open
