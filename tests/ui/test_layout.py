"""Controls never hide: at any window size from 800×600 up, after a long
Undo label, every action's button, slider and box is visible and inside the window, reachable
by scrolling the panel where it must, and long texts elide instead of widening anything."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, QRect  # noqa: E402
from PySide6.QtWidgets import (
    QAbstractSlider,
    QAbstractSpinBox,
    QComboBox,
    QScrollBar,
    QToolButton,  # noqa: E402
    QWidget,
)

from aohm.editor import commands as C  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def window(open_window):
    return open_window(film=ROOT / "films" / "wave.film", clear_undo=False)


def rect_in_window(w, widget) -> QRect:
    return QRect(widget.mapTo(w, QPoint(0, 0)), widget.size())


def controls(tab):
    """The tab's buttons, sliders, boxes and lists (not the scroll bars, not a box's arrows)."""
    kinds = (QToolButton, QAbstractSlider, QAbstractSpinBox, QComboBox)
    return [
        c
        for c in tab.findChildren(QWidget)
        if isinstance(c, kinds) and not isinstance(c, QScrollBar) and not isinstance(c.parent(), QAbstractSpinBox)
    ]


def long_undo_label(w, qtbot):
    """A drag-like edit whose undo text is long, then one undo (the issue's steps)."""
    s = w.session
    j = s.skeleton.joint_index("RWRIST")
    for goal in ([-97.45, 169.2, 7.167], [-60.0, 120.0, 10.0]):
        w.push(lambda: C.PositionJoint(s, j, goal, best_effort=True))
    w.actions["undo"].trigger()
    assert len(w.actions["undo"].text()) > 30


@pytest.mark.parametrize("size", [(1400, 900), (1024, 640), (800, 600)])
def test_every_control_stays_reachable_and_inside_the_window(window, qtbot, size):
    w = window
    long_undo_label(w, qtbot)
    w.resize(*size)
    qtbot.wait(50)
    assert w.width() <= size[0] and w.height() <= size[1]  # nothing forces the window wider
    inside = w.rect()
    panel = w.panel
    for index in range(panel.count()):
        panel.setCurrentIndex(index)
        qtbot.wait(20)
        scroll = panel.widget(index)
        # the panel scrolls only up and down: its content fits across, beside the scroll bar
        assert scroll.widget().width() <= scroll.viewport().width(), f"tab {panel.tabText(index)} cut at {size}"
        found = controls(scroll.widget())
        assert len(found) >= 8, f"tab {panel.tabText(index)} has only {len(found)} controls"
        for c in found:
            scroll.ensureWidgetVisible(c, 0, 0)
            qtbot.wait(1)
            r = rect_in_window(w, c)
            port = QRect(scroll.viewport().mapTo(w, QPoint(0, 0)), scroll.viewport().size())
            label = getattr(c, "text", lambda: c.objectName())()
            assert c.isVisible(), f"{label} hidden at {size}"
            assert inside.contains(r), f"{label} {r} outside the window {inside} at {size}"
            assert port.contains(r), f"{label} {r} cut off by the panel {port} at {size}"
            assert scroll.horizontalScrollBar().value() == 0
            assert r.width() >= 24 and r.height() >= 12, f"{label} squeezed to {r} at {size}"
    panel.setCurrentIndex(panel.FRAME)
    # the views keep a usable size and the message bar shows its text (elided, whole in the tooltip)
    assert w.canvas.width() >= 300 and w.canvas.height() >= 250
    w.say("x" * 500 + " the end")
    label = w.message_bar.message_label
    assert label.isVisible() and label.width() > 100 and label.text().endswith("…")
    assert label.toolTip().endswith("the end")


def test_the_undo_button_elides_a_long_label_and_keeps_it_whole_in_the_tooltip(window, qtbot):
    w = window
    before = w.panel.width()
    long_undo_label(w, qtbot)
    qtbot.wait(20)
    assert w.panel.width() == before
    undo = [b for b in w.panel.findChildren(QToolButton) if b.defaultAction() is w.actions["undo"]][0]
    assert undo.sizeHint().width() < undo.fontMetrics().horizontalAdvance(w.actions["undo"].text())
    assert "position RWRIST at" in undo.toolTip()
