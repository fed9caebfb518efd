"""``aohm bench ui`` in its short mode runs in CI: every figure it promises comes out (the
times themselves are not tested)."""

import math

import pytest

pytest.importorskip("PySide6")


def test_the_short_ui_bench_reports_every_figure(qtbot):
    from aohm.bench import TOPICS
    from aohm.bench.ui import run

    assert "ui" in TOPICS
    results = run(short=True)
    names = [r.name for r in results]
    for what in ("joint drag", "slider step", "frame step", "pelvis drag, both feet pinned, 10000 frames"):
        assert f"ui {what} median" in names and f"ui {what} p90" in names
    assert any(n.startswith("ui playback 10000 frames at 120") for n in names)
    assert "ui start-up to the first painted window" in names
    for r in results:
        assert r.value > 0 and math.isfinite(r.value), r
