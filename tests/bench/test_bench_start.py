"""aohm bench start times the command's start against numpy's, interleaved, to the first line."""

import sys

import pytest

from aohm.bench import TOPICS, start
from aohm.bench.timing import Timing


def test_each_round_runs_every_command_once_in_turn_after_a_warm_up():
    calls = []
    seconds = {"a": iter([9.0, 3.0, 1.0, 2.0]), "b": iter([9.0, 6.0, 4.0, 5.0])}

    def one(args):
        calls.append(args[0])
        return next(seconds[args[0]])

    timings = start.interleaved([("a",), ("b",)], rounds=3, one=one)
    assert calls == ["a", "b"] + ["a", "b"] * 3
    # the warm-up (9 s) counts for neither: the fastest and the median of the three rounds
    assert timings == [Timing(1.0, 2.0), Timing(4.0, 5.0)]


def test_the_clock_stops_at_the_first_line_not_at_the_exit(tmp_path):
    ticks = iter([10.0, 10.5])
    # the child prints, then sleeps: the clock was read once before the start and once after the line
    seconds = start.first_line_seconds(
        ["-c", "import time; print('up', flush=True); time.sleep(0.2)"],
        str(tmp_path),
        start.child_env(),
        clock=lambda: next(ticks),
    )
    assert seconds == 0.5


def test_a_command_that_fails_is_an_error_not_a_figure(tmp_path):
    with pytest.raises(RuntimeError, match="status 3"):
        start.first_line_seconds(["-c", "print('x'); raise SystemExit(3)"], str(tmp_path), start.child_env())


def test_the_children_import_this_copy_of_the_package(tmp_path):
    args = ["-c", "import aohm, pathlib; print(pathlib.Path(aohm.__file__).resolve().parent)"]
    import subprocess

    out = subprocess.run(
        [sys.executable, *args], cwd=tmp_path, env=start.child_env(), capture_output=True, text=True, check=True
    ).stdout.strip()
    assert out == str(start.Path(start.__file__).resolve().parents[1])


def test_bench_start_reports_info_against_its_target_and_numpy_beside_it(monkeypatch):
    assert "start" in TOPICS
    fake = iter([Timing(0.1, 0.12), Timing(0.16, 0.2), Timing(0.3, 0.35)])
    monkeypatch.setattr(start, "interleaved", lambda commands: [next(fake) for _ in commands])
    numpy_only, info, help_ = start.run()
    assert info.target == "≤ 250 ms" and info.met is True
    assert info.value == pytest.approx(160.0) and info.peer_value == pytest.approx(100.0)
    assert info.ratio == pytest.approx(0.1 / 0.16) and "60 ms more than numpy alone" in info.note
    assert numpy_only.value == pytest.approx(100.0) and help_.median == pytest.approx(350.0)


def test_a_start_that_fails_is_reported_as_skipped_with_the_reason(monkeypatch):
    def failing(commands):
        raise RuntimeError("'python -m aohm info' failed (status 1)")

    monkeypatch.setattr(start, "interleaved", failing)
    (r,) = start.run()
    assert r.skipped == "'python -m aohm info' failed (status 1)" and r.value is None
