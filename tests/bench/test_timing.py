"""The timing helpers, on a scripted clock: the minimum and the median of repeated runs, the
peer run in turn with ours in the same loop, the ratio and the spread from them."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from aohm.bench import Result
from aohm.bench.timing import Timing, measure, measure_pair, ratio


class Clock:
    """A clock whose readings advance by the durations given, one per timed run. Each run starts
    from a reading of 0, so the difference the timer takes is the duration exactly (a clock
    running on from 1.000001 s would round a 1 µs run to 0.99999999 µs)."""

    def __init__(self, durations):
        self.readings = []
        for d in durations:
            self.readings += [0.0, d]
        self.readings.reverse()

    def __call__(self):
        return self.readings.pop()


@given(st.lists(st.floats(min_value=1e-6, max_value=1e3), min_size=1, max_size=25))
def test_measure_keeps_the_fastest_and_the_median_run(durations):
    import statistics

    t = measure(lambda: None, repeat=len(durations), clock=Clock(durations))
    assert t.min == pytest.approx(min(durations)) and t.median == pytest.approx(statistics.median(durations))
    assert t.spread == pytest.approx(statistics.median(durations) / min(durations) - 1)


def test_a_run_of_several_calls_is_divided_among_them():
    t = measure(lambda: None, repeat=2, number=4, clock=Clock([8.0, 4.0]))
    assert (t.min, t.median) == (1.0, 1.5)
    assert t.per(10) == Timing(0.1, 0.15)


def test_the_peer_runs_in_turn_with_ours_and_the_ratio_is_of_the_minima():
    order = []
    # rounds: ours 2, peer 40; ours 1, peer 30; ours 3, peer 50
    ours, peer = measure_pair(
        lambda: order.append("ours"), lambda: order.append("peer"), repeat=3, clock=Clock([2, 40, 1, 30, 3, 50])
    )
    assert order == ["ours", "peer"] * 3
    assert (ours.min, ours.median, peer.min, peer.median) == (1, 2, 30, 40)
    assert ratio(ours, peer) == 30.0


def test_a_peer_may_run_fewer_calls_per_round():
    calls = {"ours": 0, "peer": 0}
    measure_pair(
        lambda: calls.__setitem__("ours", calls["ours"] + 1),
        lambda: calls.__setitem__("peer", calls["peer"] + 1),
        repeat=2,
        number=5,
        peer_number=2,
        clock=Clock([5, 2, 5, 2]),
    )
    assert calls == {"ours": 10, "peer": 4}


@pytest.mark.parametrize("repeat, number", [(0, 1), (1, 0)])
def test_nothing_to_time_is_refused(repeat, number):
    with pytest.raises(ValueError):
        measure(lambda: None, repeat=repeat, number=number)


def test_a_timed_figure_is_judged_on_its_fastest_run_and_shows_the_median():
    from aohm.cli.bench import line

    r = Result.timed("stage 1", Timing(0.009, 0.012), "ms", 1e3, "loop", Timing(0.9, 1.2), target="≤ 10")
    assert r.value == pytest.approx(9.0) and r.median == pytest.approx(12.0) and r.met is True
    assert r.ratio == pytest.approx(100.0) and r.peer_value == pytest.approx(900.0)
    d = r.as_dict()
    assert d["spread"] == pytest.approx(1 / 3) and d["median"] == pytest.approx(12.0)
    text = line(r)
    assert text.startswith("✓ stage 1: 9 ms (fastest; median 12, spread 33 %)") and "ratio 100×" in text
    assert Result("plain", 3.0, "ms").spread is None and "fastest" not in line(Result("plain", 3.0, "ms"))
