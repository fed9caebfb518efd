"""INTER-POL in the window: the message bar says what was held and what the motion lint found,
and the frames it flags are marked on the timeline."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from aohm.editor.session import Session  # noqa: E402
from aohm.model.film import Film  # noqa: E402
from aohm.model.pose import Pose  # noqa: E402
from aohm.motion.command import apply_command  # noqa: E402
from aohm.motion.library import load_library  # noqa: E402
from aohm.ui import dialogs  # noqa: E402
from aohm.ui.main_window import MainWindow  # noqa: E402


def _steps_window(qtbot):
    session = Session()
    sk = session.skeleton
    lib, _ = load_library(user_path=False, skeleton=sk)
    p0 = Pose.initial(sk)
    poses = [apply_command(sk, p0, lib.get(n), lib).pose for n in ("STEP-RIGHT", "STEP-LEFT")]
    session = Session(Film(sk, np.stack([p.root for p in poses]), np.stack([p.angles for p in poses])))
    w = MainWindow(session)
    qtbot.addWidget(w, before_close_func=lambda w: w.session.mark_saved())
    w.show()
    qtbot.waitExposed(w)
    return w


@pytest.mark.parametrize("mode, clean", [("spline", True), ("linear", False)])
def test_inter_pol_reports_the_lint_and_marks_flagged_frames(qtbot, monkeypatch, mode, clean):
    w = _steps_window(qtbot)
    monkeypatch.setattr(dialogs, "ask_interpolation", lambda parent, modes: (9, mode))
    w.actions["interpolate"].trigger()
    assert len(w.session.film) == 11
    text = w.message_bar.message_label.toolTip() or w.message_bar.message_label.text()
    if clean:
        assert "clean: 1 gap checked" in text and len(w.timeline.strip.flagged) == 0
    else:
        # eq. 5 swings the right thigh through the (θ, φ) rectangle: the legs cross
        assert "the legs cross" in text
        assert len(w.timeline.strip.flagged) and set(w.timeline.strip.flagged) <= set(range(2, 11))
