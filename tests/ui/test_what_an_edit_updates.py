"""Speed by design: a pose edit updates what changed — the posed figure,
the values shown, the message — and rebuilds neither the joint editor's ranges nor the
timeline's marks; the figure is posed once per edit."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("PySide6")

from aohm.editor import commands as C  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def window(open_window):
    return open_window(film=ROOT / "films" / "wave.film")


def test_a_drag_rebuilds_no_ranges_no_timeline_marks_and_poses_once_per_step(window, monkeypatch):
    import aohm.render.scene as scene_module
    from aohm.ui.panel import JointEditor
    from aohm.ui.frame_strip import FrameStrip

    calls = {"configure": 0, "strip": 0, "pose": 0}
    real_configure, real_strip = JointEditor._configure, FrameStrip._draw_strip
    real_fk = scene_module.forward_pose
    monkeypatch.setattr(
        JointEditor,
        "_configure",
        lambda self: calls.__setitem__("configure", calls["configure"] + 1) or real_configure(self),
    )
    monkeypatch.setattr(
        FrameStrip, "_draw_strip", lambda self: calls.__setitem__("strip", calls["strip"] + 1) or real_strip(self)
    )
    monkeypatch.setattr(
        scene_module, "forward_pose", lambda *a: calls.__setitem__("pose", calls["pose"] + 1) or real_fk(*a)
    )
    s = window.session
    j = s.skeleton.joint_index("RWRIST")
    gesture = C.new_gesture("drag")
    steps = 12
    for i in range(steps):
        window.push(
            lambda: C.PositionJoint(s, j, [-40.0 - i, 120.0 + i, 10.0], best_effort=True, gesture=gesture, quick=True),
            quiet=True,
        )
        window.timeline.strip.repaint()
    assert calls["configure"] == 0 and calls["strip"] == 0
    assert calls["pose"] == steps  # the canvas poses each step's figure once
    assert window.undo_stack.count() == 1
