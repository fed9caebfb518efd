"""The joint panel in anatomical terms: rows named by the joint's axes, zero at rest, sliders
spanning the allowed interval (written under them), a typed value outside stopping at the
boundary with the message, one undo step per edit; θ φ ψ one tick away."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import Qt  # noqa: E402

from aohm.editor import commands as C  # noqa: E402
from aohm.editor.anatomical_edit import allowed_intervals  # noqa: E402
from aohm.model.anatomy import anatomical  # noqa: E402
from aohm.model.pose import limit_mask  # noqa: E402
from aohm.motion.library import load_library  # noqa: E402
from tests.conftest import BVH_DIR  # noqa: E402


@pytest.fixture
def window(open_window):
    return open_window()


def choose(window, name):
    editor = window.panel.joint_editor
    window.session.select(window.session.skeleton.joint_index(name))
    return editor


def shown(editor):
    return [(editor.names[k].text(), editor.spins[k].value()) for k in range(3) if editor.names[k].isVisibleTo(editor)]


def test_the_rows_are_the_joints_anatomical_axes_and_read_zero_at_rest(window):
    editor = choose(window, "LHIP")
    assert shown(editor) == [("flexion", 0.0), ("abduction", 0.0), ("rotation", 0.0)]
    assert "flexion + / extension −" in editor.sliders[0].toolTip()
    editor = choose(window, "RKNEE")
    assert shown(editor) == [("flexion", 0.0), ("rotation", 0.0)]  # a hinge: no abduction row
    editor = choose(window, "LWRIST")
    assert shown(editor) == [("flexion", 0.0), ("deviation", 0.0)]
    for j in range(len(window.session.skeleton)):
        window.session.select(j)
        assert all(v == 0.0 for _, v in shown(editor))


def test_the_slider_spans_the_allowed_interval_and_says_it(window):
    s = window.session
    editor = choose(window, "LHIP")
    j = s.skeleton.joint_index("LHIP")
    ((lo, hi),) = allowed_intervals(s.skeleton, j, s.pose.angles[j], "flexion")
    assert editor.sliders[0].minimum() == int(np.ceil(lo * 10)) and editor.sliders[0].maximum() == int(
        np.floor(hi * 10)
    )
    assert editor.ranges[0].text() == f"allowed {round(lo, 1):g}° to {round(hi, 1):g}°"
    knee = choose(window, "LKNEE")
    assert knee.sliders[0].minimum() == 0 and knee.sliders[0].maximum() == 1400
    assert knee.ranges[0].text() == "allowed 0° to 140°"


def test_a_typed_flexion_is_one_undo_step_and_holds_the_other_axes(window, qtbot):
    s = window.session
    editor = choose(window, "LHIP")
    j = s.skeleton.joint_index("LHIP")
    editor.spins[1].setValue(15.0)
    box = editor.spins[0]
    box.setFocus()
    box.lineEdit().selectAll()
    qtbot.keyClicks(box, "45")
    qtbot.keyClick(box, Qt.Key_Return)
    assert np.allclose(anatomical(s.skeleton, j, s.pose.angles[j]), [45, 15, 0], atol=1e-9)
    assert window.undo_stack.count() == 2 and window.undo_stack.text(1) == "rotate LHIP flexion to 45°"
    window.actions["undo"].trigger()
    assert np.allclose(anatomical(s.skeleton, j, s.pose.angles[j]), [0, 15, 0], atol=1e-9)
    assert box.value() == pytest.approx(0.0, abs=1e-9)


def test_a_typed_value_outside_stops_at_the_boundary_with_the_message(window, qtbot):
    s = window.session
    editor = choose(window, "RELBOW")
    j = s.skeleton.joint_index("RELBOW")
    box = editor.spins[0]
    box.setFocus()
    box.lineEdit().selectAll()
    qtbot.keyClicks(box, "160")
    qtbot.keyClick(box, Qt.Key_Return)
    assert anatomical(s.skeleton, j, s.pose.angles[j])[0] == pytest.approx(145.0, abs=1e-6)
    assert box.value() == pytest.approx(145.0) and editor.sliders[0].value() == 1450
    text, level = window.message_bar.last_message
    assert level == "warning" and "RELBOW flexion stops at 145° here: allowed 0–145° at rotation 0°" in text
    assert "(160° is outside)" in text and window.undo_stack.count() == 1
    # a slider's span ends at the hip's polygon: dragged to its end, the hip is at the boundary
    # and inside the limits, in one undo step
    hip = choose(window, "RHIP")
    slider = hip.sliders[0]
    slider.setSliderDown(True)
    hip._start_gesture(0)
    for v in (300, 700, 1100, slider.maximum()):
        slider.setValue(v)
    hip._end_gesture(0)
    slider.setSliderDown(False)
    r = s.skeleton.joint_index("RHIP")
    ((lo, hi),) = allowed_intervals(s.skeleton, r, s.pose.angles[r], "flexion")
    assert anatomical(s.skeleton, r, s.pose.angles[r])[0] == pytest.approx(slider.maximum() / 10)
    assert hi - 0.1 < slider.maximum() / 10 <= hi and limit_mask(s.skeleton, s.pose.angles[None]).all()
    assert window.undo_stack.count() == 2


def test_a_crouch_shows_the_knees_bent_118(window):
    s = window.session
    lib, _ = load_library(user_path=False, skeleton=s.skeleton)
    window.push(lambda: C.ApplyMenuCommand(s, "CROUCH", lib))
    editor = choose(window, "LKNEE")
    assert shown(editor)[0] == ("flexion", pytest.approx(118.0))
    assert editor.sliders[0].value() == 1180
    assert "θ φ ψ 118, 0, 0 (as filed)" in editor.limits_label.text()


def test_the_thesis_box_switches_the_rows_to_theta_phi_psi(window):
    s = window.session
    editor = choose(window, "LHIP")
    editor.set_thesis_terms(True)
    j = s.skeleton.joint_index("LHIP")
    assert [editor.names[k].text() for k in range(3)] == ["θ  theta", "φ  phi", "ψ  psi"]
    assert editor.spins[0].value() == pytest.approx(s.pose.angles[j, 0], abs=0.005)  # 40.24, the rest θ
    editor.spins[0].setValue(45.0)
    assert s.pose.angles[j, 0] == 45.0
    editor.set_thesis_terms(False)
    assert editor.names[0].text() == "flexion" and editor.spins[0].value() != 0.0


def test_a_captures_joints_show_theta_phi_psi(open_window):
    window = open_window(film=BVH_DIR / "mocapbank_19joints.bvh")
    editor = window.panel.joint_editor
    window.session.select(1)
    assert not editor.anatomical and editor.names[0].text() == "θ  theta"


def test_the_spans_follow_an_edit_of_another_axis(window, qtbot):
    s = window.session
    editor = choose(window, "LHIP")
    j = s.skeleton.joint_index("LHIP")
    before = editor.ranges[0].text()
    editor.spins[1].setValue(30.0)  # abduction 30°: the polygon narrows the flexion
    ((lo, hi),) = allowed_intervals(s.skeleton, j, s.pose.angles[j], "flexion")
    want = f"allowed {round(lo, 1):g}° to {round(hi, 1):g}°"
    assert want != before
    qtbot.waitUntil(lambda: editor.ranges[0].text() == want, timeout=3000)
    assert editor.sliders[0].maximum() == int(np.floor(hi * 10))
