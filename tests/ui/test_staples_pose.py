"""Copy / paste / paste flipped / mirror pose in the window, with the system clipboard."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import Qt  # noqa: E402
from PySide6.QtGui import QGuiApplication  # noqa: E402

from aohm.editor.session import Session  # noqa: E402
from aohm.kinematics.fk import forward_pose  # noqa: E402
from aohm.model.mirror import symmetry_of  # noqa: E402
from aohm.ui.main_window import MainWindow  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WAVE = ROOT / "films" / "wave.film"


@pytest.fixture
def window(qtbot):
    w = MainWindow(Session())
    qtbot.addWidget(w, before_close_func=lambda w: w.session.mark_saved())
    w.show()
    qtbot.waitExposed(w)
    w.activateWindow()
    qtbot.waitActive(w)
    w.canvas.setFocus()
    assert w.open_path(WAVE)
    w.undo_stack.clear()
    return w


def ix(w, name):
    return w.session.skeleton.index[name]


def test_copy_the_selected_arm_and_paste_it_on_another_frame(window, qtbot):
    s = window.session
    s.go_to(2)
    s.select("RSHOULDER")
    arm = [ix(window, n) for n in ("RSHOULDER", "RELBOW", "RWRIST")]
    copied = s.pose.angles[arm].copy()
    qtbot.keyClick(window.canvas, Qt.Key_C, Qt.ControlModifier)
    assert "pose-joints RSHOULDER RELBOW RWRIST" in QGuiApplication.clipboard().text()
    s.go_to(1)
    before = s.pose.copy()
    qtbot.keyClick(window.canvas, Qt.Key_V, Qt.ControlModifier)
    assert np.array_equal(s.pose.angles[arm], copied)
    others = [j for j in range(len(s.skeleton)) if j not in arm]
    assert np.array_equal(s.pose.angles[others], before.angles[others])
    assert np.array_equal(s.film.angles[0], s.pose.angles)  # stored in frame 1
    window.undo_stack.undo()  # one undo step puts frame 1 back
    assert s.pose == before and np.array_equal(s.film.angles[0], before.angles)


def test_paste_flipped_lands_on_the_other_side_as_its_mirror(window, qtbot):
    s = window.session
    sk = s.skeleton
    s.go_to(3)
    s.select("RSHOULDER")
    window.pose_actions.copy()
    source = forward_pose(sk, s.pose).positions
    s.go_to(1)
    qtbot.keyClick(window.canvas, Qt.Key_V, Qt.ControlModifier | Qt.ShiftModifier)
    # the left arm now hangs where the right arm's reflection does (the shoulders are symmetric)
    got = forward_pose(sk, s.pose).positions
    for left, right in (("LELBOW", "RELBOW"), ("LWRIST", "RWRIST")):
        assert np.allclose(got[ix(window, left)], source[ix(window, right)] * [-1, 1, 1], atol=1e-9)
    assert "paste flipped LSHOULDER" in window.undo_stack.text(window.undo_stack.index() - 1)


def test_whole_pose_copy_paste_between_windows_of_the_same_figure(window, qtbot):
    s = window.session
    s.go_to(2)
    s.select(None)
    window.pose_actions.copy()
    other = MainWindow(Session())
    qtbot.addWidget(other, before_close_func=lambda w: w.session.mark_saved())
    other.pose_actions.paste(False)
    assert other.session.pose == s.pose


def test_mirror_pose_twice_is_the_pose(window, qtbot):
    s = window.session
    s.go_to(2)
    sk = s.skeleton
    before = forward_pose(sk, s.pose).positions
    qtbot.keyClick(window.canvas, Qt.Key_M, Qt.ControlModifier)
    after = forward_pose(sk, s.pose).positions
    sym = symmetry_of(sk)
    assert np.abs(after[sym.partner] - before * [-1, 1, 1]).max() < 1e-9
    window.actions["mirror_left"].trigger()  # the left side (the waving arm now) onto the right
    both = forward_pose(sk, s.pose).positions
    assert np.abs(both[sym.partner] - both * [-1, 1, 1]).max() < 1e-9
    window.undo_stack.undo()
    window.undo_stack.undo()
    assert np.abs(forward_pose(sk, s.pose).positions - before).max() < 1e-12


def test_text_that_is_no_pose_or_another_figure_is_refused(window, qtbot):
    s = window.session
    before = s.pose.copy()
    depth = window.undo_stack.count()
    QGuiApplication.clipboard().setText("hello, not a pose")
    window.pose_actions.paste(False)
    assert s.pose == before and window.undo_stack.count() == depth
    arm = (ROOT / "tests" / "data" / "arm" / "joint.file").resolve()
    from aohm.io.film import film_text
    from aohm.io.registry import load_any

    QGuiApplication.clipboard().setText(film_text(load_any(arm), figure_ref=str(arm)))
    messages = []
    s.events.message.connect(lambda text, level: messages.append((text, level)))
    window.pose_actions.paste(False)
    assert s.pose == before and window.undo_stack.count() == depth
    assert messages and messages[-1][1] == "error" and "another figure" in messages[-1][0]


def test_a_state_outside_the_limits_is_refused_and_the_rest_pasted(window):
    s = window.session
    s.go_to(2)
    s.select("RSHOULDER")
    text = window.pose_actions.copy()
    # an elbow bent past its 145° limit, by hand in the text
    lines = text.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("K "))
    words = lines[k].split()
    names = next(ln for ln in lines if ln.startswith("joints ")).split()[2:]
    col = 1 + 3 + 3 * names.index("RELBOW")
    words[col] = "170"
    lines[k] = " ".join(words)
    QGuiApplication.clipboard().setText("\n".join(lines) + "\n")
    s.go_to(1)
    before = s.pose.copy()
    messages = []
    s.events.message.connect(lambda text, level: messages.append((text, level)))
    window.pose_actions.paste(False)
    assert np.array_equal(s.pose.angles[ix(window, "RELBOW")], before.angles[ix(window, "RELBOW")])
    assert not np.array_equal(s.pose.angles[ix(window, "RSHOULDER")], before.angles[ix(window, "RSHOULDER")])
    assert any("RELBOW" in t and "170" in t for t, _ in messages)
