"""Several joints at once (under Xvfb): Shift-click and box select in the views; the selection
keyed, copied, pasted, mirrored and turned together, one undo step each."""

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QGuiApplication
from PySide6.QtTest import QTest

from tests.ui.conftest import put_film
from tests.ui.test_view_handles import _drag, _grab_and_direction, _port, _ring, _widget


@pytest.fixture
def window(open_window):
    w = open_window(size=(1300, 850))
    w.canvas.grab_image()
    if w.canvas.gl_error:
        pytest.skip(w.canvas.gl_error)
    return w


def _at(w, joint, view="front"):
    c = w.canvas
    j = w.session.skeleton.joint_index(joint)
    return c.views.cameras[view].project(w.session.posed().positions[j], _port(c, view))


def _click(c, xy, shift=False):
    QTest.mouseClick(c, Qt.LeftButton, Qt.ShiftModifier if shift else Qt.NoModifier, _widget(c, xy))


def test_shift_click_adds_and_removes_joints_and_a_plain_click_selects_one(window):
    c, s, sk = window.canvas, window.session, window.session.skeleton
    _click(c, _at(window, "LKNEE"))
    _click(c, _at(window, "RKNEE"), shift=True)
    _click(c, _at(window, "LELBOW"), shift=True)
    names = [sk.names[j] for j in s.selection]
    assert names == ["LKNEE", "RKNEE", "LELBOW"] and sk.names[s.selected] == "LELBOW"
    assert set(c.scene.selection) == set(s.selection)  # the views show them all
    _click(c, _at(window, "RKNEE"), shift=True)  # out again
    assert [sk.names[j] for j in s.selection] == ["LKNEE", "LELBOW"]
    _click(c, _at(window, "WAIST"))
    assert [sk.names[j] for j in s.selection] == ["WAIST"]


def test_box_select_takes_the_joints_inside_the_box(window, qtbot):
    c, s, sk = window.canvas, window.session, window.session.skeleton
    # a box round both legs below the hips in FRONT
    knees = [_at(window, n) for n in ("LKNEE", "RKNEE", "LANKLE", "RANKLE")]
    lo = np.min(knees, axis=0) - 12
    hi = np.max(knees, axis=0) + 12
    QTest.mousePress(c, Qt.LeftButton, Qt.ShiftModifier, _widget(c, lo))
    for t in np.linspace(0.2, 1.0, 5):
        QTest.mouseMove(c, _widget(c, lo + t * (hi - lo)))
        qtbot.wait(5)
    QTest.mouseRelease(c, Qt.LeftButton, Qt.ShiftModifier, _widget(c, hi))
    assert {sk.names[j] for j in s.selection} == {"LKNEE", "RKNEE", "LANKLE", "RANKLE"}
    assert window.undo_stack.count() == 0  # selecting is not an edit


def test_the_selection_is_keyed_together_in_one_undo_step(window):
    s, sk = window.session, window.session.skeleton
    put_film(window, 20, [1, 20])
    s.go_to(8)
    joints = [sk.joint_index(n) for n in ("LHIP", "RKNEE", "NECK")]
    s.select_many(joints)
    window.actions["key_joint"].trigger()  # Shift+K
    assert sorted(np.flatnonzero(s.film.joint_keys[7])) == sorted(joints)
    assert window.undo_stack.count() == 1
    window.undo_stack.undo()
    assert not s.film.joint_keys[7].any()


def test_a_ring_turns_the_selection_together_and_stops_each_at_its_limit(window, qtbot):
    c, s, sk = window.canvas, window.session, window.session.skeleton
    lk, rk = sk.joint_index("LKNEE"), sk.joint_index("RKNEE")
    s.select_many([rk, lk], active=lk)
    c.grab_image()
    before = s.pose.copy()
    start, t = _grab_and_direction(c, _ring(c, lk, 0), "side")
    _drag(c, qtbot, start, [start + t * k for k in range(3, 31, 3)])
    turned = s.pose.angles - before.angles
    assert turned[lk, 0] > 5 and turned[rk, 0] == pytest.approx(turned[lk, 0])
    turned[[lk, rk], 0] = 0.0
    assert np.all(turned == 0.0)
    assert window.undo_stack.count() == 1
    # far on: both stop at 140°, and the message says so
    c.grab_image()
    start, t = _grab_and_direction(c, _ring(c, lk, 0), "side")  # the body came down: the ring too
    _drag(c, qtbot, start, [start + t * k for k in range(20, 600, 40)])
    assert s.pose.angles[lk, 0] == pytest.approx(140.0, abs=1e-4)
    assert s.pose.angles[rk, 0] == pytest.approx(140.0, abs=1e-4)
    assert "LKNEE θ stops at 140°" in window.message_bar.last_message[0]
    assert window.undo_stack.count() == 2
    window.undo_stack.undo()
    window.undo_stack.undo()
    assert np.array_equal(s.pose.angles, before.angles)


def test_copy_and_paste_of_the_selection_take_just_those_joints(window):
    s, sk = window.session, window.session.skeleton
    put_film(window, 10, [1, 10])
    s.go_to(1)
    le, rk = sk.joint_index("LELBOW"), sk.joint_index("RKNEE")
    window.rotate(le, 0, 60.0)
    window.rotate(rk, 0, 45.0)
    s.select_many([le, rk])
    text = window.pose_actions.copy()
    assert text.rstrip().endswith("LELBOW RKNEE")
    assert QGuiApplication.clipboard().text() == text
    s.go_to(10)
    target = s.pose.copy()
    window.actions["paste_pose"].trigger()
    pasted = s.pose.angles != target.angles
    assert set(np.flatnonzero(pasted.any(1))) == {le, rk}
    assert s.pose.angles[le, 0] == pytest.approx(60.0) and s.pose.angles[rk, 0] == pytest.approx(45.0)


def test_mirror_selection_gives_each_selected_joint_its_partners_state_mirrored(window):
    s, sk = window.session, window.session.skeleton
    re_, le = sk.joint_index("RELBOW"), sk.joint_index("LELBOW")
    rs, ls = sk.joint_index("RSHOULDER"), sk.joint_index("LSHOULDER")
    window.rotate(re_, 0, 70.0)
    window.rotate(rs, 2, 30.0)
    before = s.pose.copy()
    s.select_many([le, ls])
    window.actions["mirror_selection"].trigger()
    from aohm.model.mirror import mirror_pose

    mirrored = mirror_pose(sk, before, "both")
    assert np.allclose(s.pose.angles[[le, ls]], mirrored.angles[[le, ls]])
    others = [j for j in range(len(sk)) if j not in (le, ls)]
    assert np.array_equal(s.pose.angles[others], before.angles[others])
    assert s.pose.angles[le, 0] == pytest.approx(70.0)
    window.undo_stack.undo()
    assert np.array_equal(s.pose.angles, before.angles)
