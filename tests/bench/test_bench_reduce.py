"""``aohm bench reduce``: its inputs and its independent error figure (timings are not tested)."""

from __future__ import annotations

import numpy as np

from aohm.bench import reduce as bench_reduce
from aohm.model.film import Film


def test_without_the_captures_the_topic_is_skipped_with_the_reason(monkeypatch, tmp_path):
    monkeypatch.setattr(bench_reduce, "BVH_DIR", tmp_path / "absent")
    (r,) = bench_reduce.run()
    assert r.skipped and "not found" in r.skipped


def test_the_worst_error_figure_is_zero_for_a_film_that_is_its_own_inbetweens(skeleton):
    from aohm.interp import inbetween

    keys = Film(
        skeleton,
        np.broadcast_to(skeleton.rest_root(), (2, 3)),
        skeleton.rest_state + np.array([0.0, 20.0])[:, None, None] * skeleton.free[None],
    )
    made, _ = inbetween(keys, 9)
    assert bench_reduce.worst_error_cm(made, made) < 1e-9
    moved = made.copy()
    moved.angles[5] += 10.0 * skeleton.free
    # the figure compares with the original frames, so a changed inbetween shows as an error
    truth = Film(skeleton, moved.roots, moved.angles)
    assert bench_reduce.worst_error_cm(truth, made) > 0.1


def test_the_walk_is_also_reduced_in_centimetres(bvh_dir):
    names = [(n, how) for n, how, _ in bench_reduce._films()]
    assert ("walk_23joints_xyz.bvh", "in cm (in × 2.54)") in names
    assert all(not n.startswith("biovision") for n, _ in names)  # 2 frames: nothing to reduce


def test_a_reduction_is_timed_repeatedly_and_its_fastest_run_is_the_figure(monkeypatch):
    calls = []
    monkeypatch.setattr(bench_reduce, "reduce_keys", lambda film, tol, **kw: calls.append((tol, kw)) or len(calls))
    walls = iter([0.0, 3.0, 10.0, 11.0, 20.0, 22.0])  # runs of 3, 1 and 2 s
    cpus = iter([0.0, 0.5, 1.0, 1.25, 2.0, 2.75])
    r, timing, cpu = bench_reduce.timed_reduction(
        "film", 1.0, repeat=3, clock=lambda: next(walls), cpu_clock=lambda: next(cpus), stage2=False
    )
    assert calls == [(1.0, {"stage2": False})] * 3 and r == 3
    assert (timing.min, timing.median) == (1.0, 2.0) and cpu == 0.25  # the CPU time of the fastest run
