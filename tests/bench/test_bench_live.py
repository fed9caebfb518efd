"""aohm bench live measures on the film the issue names and says what it measured."""

import numpy as np

from aohm.bench import TOPICS
from aohm.bench.live import live_film, run
from aohm.interp import live


def test_the_bench_film_has_a_key_every_ten_frames_and_agrees_with_them():
    film = live_film(frames=201, every=10)
    assert len(film) == 201 and film.key_numbers == list(range(1, 202, 10))
    assert not film.baked.any() and live.disagreement(film) is None


def test_bench_live_reports_its_figures_against_their_targets():
    assert "live" in TOPICS
    results = run(edits=2)
    assert [r.target for r in results] == [
        "≤ 3 ms",
        "≤ 3 ms",
        "≤ 0.5 s",
        "≤ 1 s",
        "≤ 2 times",
        "≤ 16 ms",
        None,
        "≤ 16 ms",
        None,
    ]
    assert "layer" in results[5].name and "under a layer" in results[6].name
    assert "both feet pinned" in results[7].name and "without pins" in results[8].note
    assert all(r.value is not None and np.isfinite(r.value) and r.value > 0 for r in results)
    assert results[3].note == "agrees with its keys"
