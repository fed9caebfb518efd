"""Key reduction: the error bound is checked here independently of the reducer
— the written film is read back, its keys inbetweened afresh by ``aohm.interp.inbetween`` and
every joint and end-effector compared by forward kinematics with the original frames."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from aohm.interp import inbetween
from aohm.interp.reduce import ReductionError, reduce_keys
from aohm.io.bvh import load_bvh
from aohm.io.film import load_film, save_film
from aohm.io.units import scaled_film
from aohm.kinematics.fk import forward
from aohm.model.film import Film

from tests.interp.helpers import in_limit_states

CAPTURES = ("walk_23joints_xyz.bvh", "mocapbank_19joints.bvh", "mixamo_55joints.bvh")


def points(film):
    """Joints and end-effectors of every frame, straight from forward kinematics."""
    p = forward(film.skeleton, film.roots, film.angles)
    return np.concatenate([p.positions, p.effectors], axis=1)


def worst_distance(a, b) -> float:
    return float(np.linalg.norm(points(a) - points(b), axis=-1).max())


def reinterpolated(path, **options):
    """The film on disk with its inbetweens made again from its keys alone."""
    film = load_film(path)
    cleared = Film(film.skeleton, film.roots.copy(), film.angles.copy(), film.keys.copy(), film.fps)
    # the inbetweens on disk play no part: scramble them before inbetweening again
    inb = ~cleared.keys
    cleared.angles[inb] += 17.0
    out, _ = inbetween(cleared, None, **options)
    return film, out


@pytest.mark.parametrize("name", CAPTURES)
def test_every_real_capture_comes_back_within_the_tolerance_from_its_keys(bvh_dir, tmp_path, name):
    capture = load_bvh(bvh_dir / name)
    tol = 1.0
    result = reduce_keys(capture, tol)
    path = tmp_path / "reduced.film"
    save_film(result.film, path)
    written, again = reinterpolated(path)
    assert len(written) == len(capture)
    assert written.keys[0] and written.keys[-1]
    assert written.keys.sum() < len(capture)  # something was reduced
    assert worst_distance(capture, again) <= tol + 1e-9  # keys alone give the capture back
    assert worst_distance(capture, written) <= tol + 1e-9  # and the written inbetweens are those
    # the key-frames themselves are the capture's frames, exactly
    k = written.keys
    np.testing.assert_allclose(points(written)[k], points(capture)[k], atol=1e-6)
    assert result.worst_cm == pytest.approx(worst_distance(capture, again), abs=1e-6)


def test_the_walk_in_centimetres_comes_back_within_a_centimetre_from_its_written_keys(bvh_dir, tmp_path):
    # the case: the capture in real cm (the file is in inches), the default inbetweener
    walk = scaled_film(load_bvh(bvh_dir / "walk_23joints_xyz.bvh"), 2.54)
    result = reduce_keys(walk, 1.0)
    path = tmp_path / "walk.film"
    save_film(result.film, path)
    written, again = reinterpolated(path)
    assert worst_distance(walk, again) <= 1.0 + 1e-9
    assert written.key_numbers == result.film.key_numbers and result.kept < len(walk)


def test_the_walk_in_centimetres_at_half_a_centimetre_without_stage2_in_slerp(bvh_dir):
    walk = scaled_film(load_bvh(bvh_dir / "walk_23joints_xyz.bvh"), 2.54)
    result = reduce_keys(walk, 0.5, "slerp", stage2=False)
    again, _ = inbetween(result.film, None, "slerp", stage2=False)
    assert worst_distance(walk, again) <= 0.5 + 1e-9
    assert result.kept < len(walk)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.integers(0, 10_000),
    st.lists(st.integers(3, 25), min_size=1, max_size=4),
    st.sampled_from([0.3, 1.0, 4.0]),
    st.sampled_from(["linear", "spline"]),
)
def test_a_film_made_by_the_inbetweener_from_few_keys_is_reduced_within_bound(skeleton, seed, gaps, tol, mode):
    rng = np.random.default_rng(seed)
    states = in_limit_states(skeleton, rng, len(gaps) + 1, spread=40.0)
    roots = skeleton.rest_root() + rng.uniform(-20, 20, (len(gaps) + 1, 3)) * [1, 0, 1]
    made, _ = inbetween(Film(skeleton, roots, states), list(gaps), mode, stage2=False)
    truth = Film(skeleton, made.roots, made.angles)  # every frame a key, as a capture
    result = reduce_keys(truth, tol, mode, stage2=False)
    again, _ = inbetween(result.film, None, mode, stage2=False)
    assert worst_distance(truth, again) <= tol + 1e-9
    assert result.film.keys[0] and result.film.keys[-1]
    assert result.kept <= len(truth)


@pytest.mark.parametrize("frames", [5, 40, 130])
def test_motion_the_inbetweener_makes_from_its_two_ends_keeps_only_them(skeleton, frames):
    # eq. 5 from the first to the last frame, inside the limits: every frame between is exactly
    # what the two ends give, so the seeds between them all go
    a = skeleton.rest_state
    b = a + 10.0 * skeleton.free * (skeleton.rest_state == a)
    made, report = inbetween(
        Film(skeleton, [skeleton.rest_root(), skeleton.rest_root() + [30, 0, 40]], [a, b]),
        frames - 2,
        "linear",
        stage2=False,
    )
    assert not report.corrected
    truth = Film(skeleton, made.roots, made.angles)
    result = reduce_keys(truth, 0.1, "linear", stage2=False)
    assert result.film.key_numbers == [1, frames] and result.worst_cm < 1e-9
    still = Film(skeleton, np.broadcast_to(made.roots[0], (frames, 3)), np.broadcast_to(a, (frames, len(skeleton), 3)))
    assert reduce_keys(still, 0.1).film.key_numbers == [1, frames]


def test_the_input_film_is_not_changed_and_short_films_keep_every_frame(skeleton, rng):
    states = in_limit_states(skeleton, rng, 30, spread=30.0)
    film = Film(skeleton, np.broadcast_to(skeleton.rest_root(), (30, 3)), states)
    before = (film.roots.copy(), film.angles.copy(), film.keys.copy())
    reduce_keys(film, 1.0)
    for a, b in zip(before, (film.roots, film.angles, film.keys)):
        np.testing.assert_array_equal(a, b)
    for n in (1, 2):
        r = reduce_keys(film.frames(range(1, n + 1)), 1.0)
        assert r.kept == n and r.worst_cm == 0.0


@pytest.mark.parametrize("bad", [0, -1, float("nan"), float("inf"), "x"])
def test_a_tolerance_that_is_not_a_positive_number_is_refused(skeleton, bad):
    with pytest.raises(ReductionError, match="tolerance"):
        reduce_keys(Film.single(skeleton), bad)


def test_an_unknown_mode_is_refused(skeleton):
    with pytest.raises(ReductionError, match="mode"):
        reduce_keys(Film.single(skeleton), 1.0, "cubic")
