"""The bugs an animator met trying the editor (issue 23, "Bugs seen"), each pinned by a test that
failed before its fix."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402

from aohm.editor import commands as C  # noqa: E402
from aohm.model.film import Film  # noqa: E402
from aohm.ui import dialogs  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
WAVE = ROOT / "films" / "wave.film"


@pytest.fixture
def window(open_window, qtbot):
    w = open_window(size=(1400, 900))
    w.activateWindow()
    qtbot.waitActive(w)
    return w


def test_ctrl_z_in_a_focused_spin_box_undoes_the_windows_last_edit(window, qtbot):
    s = window.session
    j = s.skeleton.joint_index("RELBOW")
    s.select(j)
    box = window.panel.joint_editor.spins[0]
    before = s.pose.angles[j].copy()
    box.setFocus()
    qtbot.waitUntil(lambda: window.focusWidget() is box)
    box.lineEdit().selectAll()
    QTest.keyClicks(box, "40")
    QTest.keyClick(box, Qt.Key_Return)
    assert s.pose.angles[j, 0] == pytest.approx(40.0) and window.undo_stack.index() == 1
    QTest.keyClick(box, Qt.Key_Z, Qt.ControlModifier)          # the box still has the focus
    assert window.undo_stack.index() == 0
    assert np.array_equal(s.pose.angles[j], before)
    assert box.value() == pytest.approx(before[0])                # the box shows the pose again
    QTest.keyClick(box, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    assert window.undo_stack.index() == 1 and s.pose.angles[j, 0] == pytest.approx(40.0)
