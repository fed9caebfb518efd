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


def test_latencies_leave_out_the_warm_up_and_say_their_spread():
    from aohm.bench.ui import _latency_results

    median, p90 = _latency_results("step", [90.0, 80.0] + [float(x) for x in range(1, 11)], "≤ 16 ms", warm_up=2)
    assert median.value == 5.5 and abs(p90.value - 9.1) < 1e-9  # of 1..10, the warm-up's 90 and 80 left out
    assert p90.target == "≤ 16 ms" and median.target is None
    assert "10 events after 2 not counted" in p90.note and "fastest 1 ms" in p90.note
    assert f"spread {(9.1 / 5.5 - 1) * 100:.0f} %" in p90.note
