"""Benchmark figures judged against their targets; the timings themselves are not tested."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from aohm.bench import Result
from aohm.bench.targets import target_met

finite = st.floats(min_value=-1e9, max_value=1e9, allow_nan=False)
apart = lambda a, b: not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)  # noqa: E731


@given(finite, finite)
def test_at_most_and_at_least_compare_the_value(value, bound):
    if apart(value, bound):
        assert target_met(f"≤ {bound!r}", value, "ms") is (value < bound)
        assert target_met(f"≥ {bound!r}", value, "ms") is (value > bound)
    else:  # equal up to rounding meets both
        assert target_met(f"≤ {bound!r}", value, "ms") and target_met(f"≥ {bound!r}", value, "ms")


@given(st.floats(min_value=1e-3, max_value=1e6), st.floats(min_value=1e-3, max_value=1e3))
def test_a_target_in_seconds_judges_a_figure_in_milliseconds(ms, seconds):
    if apart(ms / 1000, seconds):
        assert target_met(f"≤ {seconds!r} s", ms, "ms") is (ms / 1000 < seconds)


def test_the_targets_the_benchmarks_write():
    assert target_met("≤ 100 µs", 105.6, "µs") is False  # the leg solve the issue saw as a pass
    assert target_met("≤ 100 µs", 99.0, "µs") is True
    assert target_met("≤ 100 µs, ≥ 400× ikpy", 80, "µs", ratio=500) is True
    assert target_met("≤ 100 µs, ≥ 400× ikpy", 80, "µs", ratio=300) is False
    assert target_met("≤ 100 µs, ≥ 400× ikpy", 80, "µs", ratio=None) is None  # peer absent: not judged
    assert target_met("≤ 100 µs, ≥ 400× ikpy", 120, "µs", ratio=None) is False  # still a miss
    assert target_met("ratio ≥ 20", 5.0, "ms", ratio=28.6) is True
    assert target_met("100 %", 100.0, "%") is True and target_met("100 %", 99.9, "%") is False
    assert target_met("0", 0, "solves") is True and target_met("0", 1, "solves") is False
    assert target_met("≥ 5e6", 2.4e6, "transforms/s") is False
    assert target_met("fast", 1.0, "s") is None and target_met(None, 1.0, "s") is None
    assert target_met("≤ 5 frames", 1.0, "s") is None  # another unit cannot be judged
    assert target_met("≤ 10 µs", 10.43, "µs per goal") is False and target_met("≤ 1 ms", 10.0, "µs per goal") is True


def test_a_skipped_figure_has_no_value_and_is_not_judged():
    r = Result("bvh import", None, "s", target="≤ 1 s", skipped="capture not found")
    d = r.as_dict()
    assert d["value"] is None and d["skipped"] == "capture not found" and d["met"] is None
    legacy = Result("ui", float("nan"), "ms", note="skipped: no display")  # NaN means not measured
    assert legacy.skipped == "no display" and legacy.value is None and legacy.note is None
    measured = Result("fk", 3.0, "ms", target="≤ 10")
    assert measured.as_dict()["skipped"] is None and measured.met is True


def test_bench_prints_marks_and_skipped_work_and_exits_0(monkeypatch, tmp_path, capsys):
    import json

    import aohm.bench.bvh as bvh
    from aohm.cli import main
    from aohm.cli.bench import line

    monkeypatch.setattr(bvh, "BVH_DIR", tmp_path)  # no capture: the topic is skipped
    assert main(["bench", "bvh"]) == 0
    out = capsys.readouterr().out
    assert "bvh import: skipped: " in out and "nan" not in out
    assert main(["bench", "bvh", "--json"]) == 0
    (r,) = json.loads(capsys.readouterr().out)["results"]
    assert r["value"] is None and "not found" in r["skipped"]
    assert line(Result("leg", 105.6, "µs", target="≤ 100 µs")).startswith("✗ leg: 105.6 µs")
    assert line(Result("arm", 45.0, "µs", target="≤ 100 µs")).startswith("✓ arm: 45 µs")
    assert line(Result("miss", 1.6e-14, "cm", target="≤ 1e-6")).startswith("✓ miss: 0 cm")
    assert line(Result("plain", 3.0, "ms")).startswith("  plain: 3 ms")


@pytest.mark.parametrize(
    "words, topics",
    [
        ([], None),
        (["all"], None),
        (["bvh"], ("bvh",)),
        (["ik", "fk", "ik"], ("ik", "fk")),
        (["fk", "all"], None),
    ],
)
def test_bench_alone_means_every_topic(words, topics):
    from aohm.bench import TOPICS
    from aohm.cli import build_parser
    from aohm.cli.bench import chosen_topics

    args = build_parser().parse_args(["bench", *words])
    assert chosen_topics(args) == (tuple(TOPICS) if topics is None else topics)


def test_an_unknown_bench_topic_exits_2(capsys):
    from aohm.cli import main

    with pytest.raises(SystemExit) as stop:
        main(["bench", "warp"])
    assert stop.value.code == 2 and "invalid choice" in capsys.readouterr().err
