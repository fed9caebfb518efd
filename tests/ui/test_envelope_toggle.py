"""View → Reach envelope: a toggle per wrist and ankle that the canvas's scene shows,
kept across a new film of the same figure."""

from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("PySide6")

from PySide6.QtWidgets import QApplication  # noqa: E402

from aohm.editor.session import Session  # noqa: E402
from aohm.ui.main_window import MainWindow  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def test_toggles_show_and_hide_each_limbs_envelope(qtbot):
    w = MainWindow(Session())
    qtbot.addWidget(w, before_close_func=lambda w: w.session.mark_saved())
    w.show()
    qtbot.waitExposed(w)
    names = sorted(k[len("envelope_") :] for k in w.actions if k.startswith("envelope_"))
    assert names == ["LANKLE", "LWRIST", "RANKLE", "RWRIST"]
    messages = []
    w.session.events.message.connect(lambda text, level: messages.append(text))
    w.actions["envelope_RWRIST"].setChecked(True)
    w.actions["envelope_LANKLE"].setChecked(True)
    assert w.canvas.scene.envelopes == {"RWRIST", "LANKLE"}
    assert any("RWRIST reach envelope" in m and "litres" in m for m in messages)
    assert w.open_path(ROOT / "films" / "wave.film")
    qtbot.waitUntil(lambda: w.canvas.scene.envelopes == {"RWRIST", "LANKLE"})
    w.actions["envelope_RWRIST"].setChecked(False)
    assert w.canvas.scene.envelopes == {"LANKLE"}
    w.grab()  # draws with an envelope shown, without error
    QApplication.processEvents()
