"""Stage 1 (thesis eq. 5): linear inbetweens, per-gap counts, key handling, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.errors import AohmError
from aohm.interp import InterpolationError, inbetween
from aohm.interp.timing import MAX_INBETWEENS_PER_GAP
from aohm.model.film import Film
from aohm.model.pose import Pose

from .helpers import in_limit_states, key_film


def _two_keys(skeleton, rng, root_shift=(0.0, 0.0, 0.0)):
    a = in_limit_states(skeleton, rng, 2, spread=30)
    roots = np.stack([skeleton.rest_root(), skeleton.rest_root() + root_shift])
    return key_film(skeleton, a, roots)


def test_two_keys_nine_inbetweens_give_eleven_frames_and_the_fifth_is_halfway(skeleton, rng):
    film = _two_keys(skeleton, rng, root_shift=(10.0, -3.0, 40.0))
    out, _ = inbetween(film, 9, "linear", stage2=False)
    assert len(out) == 11
    assert out.key_numbers == [1, 11]
    half_angles = (film.angles[0] + film.angles[1]) / 2
    half_root = (film.roots[0] + film.roots[1]) / 2
    # within ±60° of rest no wrapped parameter steps by more than 180°, so plain halves are right
    np.testing.assert_allclose(out.angles[5], half_angles, rtol=0, atol=1e-12)
    np.testing.assert_allclose(out.roots[5], half_root, rtol=0, atol=1e-12)


def test_phi_from_350_to_10_goes_through_zero(skeleton):
    # WAIST has no limits: its φ is a free azimuth, interpolated the short way round
    w = skeleton.index["WAIST"]
    a = np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)).copy()
    a[:, w] = [[20.0, 350.0, 0.0], [20.0, 10.0, 0.0]]
    out, _ = inbetween(key_film(skeleton, a), 9, "linear", stage2=False)
    phi = out.angles[:, w, 1]
    assert phi[0] == 350.0 and phi[-1] == 10.0  # the keys exactly as given
    assert abs(((phi[5] + 180) % 360) - 180) < 1e-12  # the middle is 0°
    steps = ((np.diff(phi) + 180) % 360) - 180
    np.testing.assert_allclose(steps, 2.0, atol=1e-12)  # 20° in 10 equal steps, never 340°


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31), n=st.integers(0, 12))
def test_every_inbetween_follows_equation_5(skeleton, seed, n):
    rng = np.random.default_rng(seed)
    film = _two_keys(skeleton, rng, root_shift=tuple(rng.uniform(-50, 50, 3)))
    out, report = inbetween(film, n, "linear", stage2=False)
    assert len(out) == n + 2
    a, b = film.angles
    for k in range(1, n + 1):  # eq. 5, one inbetween at a time
        expect = a + k * (b - a) / (n + 1)
        corrected = {j for f, j in report.corrected if f == k + 1}
        for j in range(len(skeleton)):
            if skeleton.names[j] not in corrected:
                np.testing.assert_allclose(out.angles[k, j], expect[j], atol=1e-9)
        np.testing.assert_allclose(
            out.roots[k], film.roots[0] + k * (film.roots[1] - film.roots[0]) / (n + 1), atol=1e-9
        )


def test_one_count_per_gap(skeleton, rng):
    film = key_film(skeleton, in_limit_states(skeleton, rng, 3, spread=20))
    out, _ = inbetween(film, [2, 5], stage2=False)
    assert len(out) == 3 + 2 + 5
    assert out.key_numbers == [1, 4, 10]
    np.testing.assert_array_equal(out.angles[[0, 3, 9]], film.angles)


def test_reinterpolating_replaces_old_inbetweens_and_keeps_keys(skeleton, rng):
    film = key_film(skeleton, in_limit_states(skeleton, rng, 3, spread=20))
    first, _ = inbetween(film, 4, stage2=False)
    again, _ = inbetween(first, 2, stage2=False)
    assert len(again) == 3 + 2 + 2
    np.testing.assert_array_equal(again.angles[again.keys], film.angles)
    np.testing.assert_array_equal(again.roots[again.keys], film.roots)
    # None keeps the film's current key times
    same, _ = inbetween(first, None, stage2=False)
    np.testing.assert_array_equal(same.keys, first.keys)
    np.testing.assert_allclose(same.angles, first.angles, atol=1e-12)


def test_an_edited_inbetween_saved_by_the_animator_is_kept_as_a_key(skeleton, rng):
    film = key_film(skeleton, in_limit_states(skeleton, rng, 2, spread=20))
    out, _ = inbetween(film, 5, stage2=False)
    pose = out.load_frame(3)
    pose.angles[skeleton.index["LELBOW"], 0] = 90.0
    out.save_frame(pose, 3)  # SAVE-FRAME marks it a key
    again, _ = inbetween(out, 5, stage2=False)
    assert again.key_numbers == [1, 7, 13]
    assert again.angles[6, skeleton.index["LELBOW"], 0] == 90.0


def test_the_input_film_is_not_changed(skeleton, rng):
    film = _two_keys(skeleton, rng, root_shift=(0, 0, 30.0))
    before = (film.roots.copy(), film.angles.copy(), film.keys.copy())
    inbetween(film, 7, "spline")
    np.testing.assert_array_equal(film.roots, before[0])
    np.testing.assert_array_equal(film.angles, before[1])
    np.testing.assert_array_equal(film.keys, before[2])


@pytest.mark.parametrize("mode", ["linear", "slerp", "spline"])
def test_missing_degrees_of_freedom_stay_at_rest(skeleton, rng, mode):
    film = key_film(skeleton, in_limit_states(skeleton, rng, 4, spread=50))
    out, _ = inbetween(film, 6, mode, tension=0.3, bias=-0.2)
    fixed = ~skeleton.free
    np.testing.assert_array_equal(
        out.angles[:, fixed], np.broadcast_to(skeleton.rest_state[fixed], (len(out), fixed.sum()))
    )


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda f: inbetween(f.frames([1]), 3), "at least two key-frames"),
        (lambda f: inbetween(f, -1), "negative"),
        (lambda f: inbetween(f, MAX_INBETWEENS_PER_GAP + 1), "allowed"),
        (lambda f: inbetween(f, [1, 2, 3]), "one per gap"),
        (lambda f: inbetween(f, 2.5), "whole number"),
        (lambda f: inbetween(f, True), "whole number"),
        (lambda f: inbetween(f, 3, "cubic"), "unknown interpolation mode"),
        (lambda f: inbetween(f, 3, "spline", tension=[0, 0, 0]), "tension"),
        (lambda f: inbetween(f, 3, "spline", bias=float("nan")), "bias"),
        (lambda f: inbetween(f, 3, ease=(0.8, 0.5)), "ease"),
        (lambda f: inbetween(f, 3, ease=(-0.1, 0.0)), "ease"),
    ],
)
def test_bad_requests_are_clear_errors_and_leave_the_film_alone(skeleton, rng, call, words):
    film = key_film(skeleton, in_limit_states(skeleton, rng, 2, spread=20))
    before = film.angles.copy()
    with pytest.raises(InterpolationError, match=words) as e:
        call(film)
    assert isinstance(e.value, AohmError) and e.value.exit_code == 2
    np.testing.assert_array_equal(film.angles, before)


def test_a_film_with_one_key_among_inbetweens_is_refused(skeleton):
    film = Film.single(skeleton)
    film.insert_frame(Pose.initial(skeleton), 2, key=False)
    with pytest.raises(InterpolationError, match="the film has 1"):
        inbetween(film, 3)


@pytest.mark.parametrize("mode", ["linear", "slerp", "spline"])
def test_a_held_pose_stays_held(skeleton, rng, mode):
    # two equal keys plant every effector (both feet too): nothing may move, in any mode
    a = in_limit_states(skeleton, rng, 1, spread=20)
    film = key_film(skeleton, np.concatenate([a, a]))
    out, report = inbetween(film, 6, mode)
    assert report.said == ["both feet and both hands held"]
    np.testing.assert_array_equal(out.angles, np.broadcast_to(a, out.angles.shape))
    np.testing.assert_array_equal(out.roots, np.broadcast_to(film.roots[0], out.roots.shape))


def test_frames_outside_the_keys_are_kept_unchanged_and_reported(skeleton, rng):
    film = key_film(skeleton, in_limit_states(skeleton, rng, 6, spread=20))
    film.roots[:] += rng.uniform(-5, 5, film.roots.shape)
    film.keys[[0, 4, 5]] = False  # frame 1 before the keys, 5 and 6 after them
    out, report = inbetween(film, 3, stage2=False)
    assert len(out) == 1 + (3 + 1) * 2 + 1 + 2
    assert report.kept_frames == [1, 11, 12]
    for old, new in ((1, 1), (5, 11), (6, 12)):
        np.testing.assert_array_equal(out.angles[new - 1], film.angles[old - 1])
        np.testing.assert_array_equal(out.roots[new - 1], film.roots[old - 1])
    assert out.key_numbers == [2, 6, 10] and not out.keys[[0, 10, 11]].any()
    # the keys themselves are where they were, and the inbetweens between them start at frame 3
    inner, _ = inbetween(Film(skeleton, film.roots[1:4], film.angles[1:4], film.keys[1:4]), 3, stage2=False)
    np.testing.assert_array_equal(out.angles[1:-2], inner.angles)
    np.testing.assert_array_equal(out.roots[1:-2], inner.roots)


def test_report_frame_numbers_count_the_kept_frames_before_the_first_key(skeleton):
    # wide random keys whose eq. 5 inbetweens cut across a limit: the corrections are numbered
    # in the new film, past the two frames kept before the first key
    sk = skeleton
    for seed in range(40):
        rng = np.random.default_rng(seed)
        keys = in_limit_states(sk, rng, 4, spread=90)
        film = key_film(sk, np.concatenate([keys[:2], keys]))
        film.keys[:2] = False
        inner = Film(sk, film.roots[2:], film.angles[2:], film.keys[2:])
        plain, rep0 = inbetween(inner, 5, "linear", stage2=False)
        if rep0.corrected:
            break
    assert rep0.corrected
    out, rep = inbetween(film, 5, "linear", stage2=False)
    assert rep.kept_frames == [1, 2]
    assert rep.corrected == [(f + 2, j) for f, j in rep0.corrected]
    np.testing.assert_array_equal(out.angles[2:], plain.angles)
    np.testing.assert_array_equal(out.angles[:2], film.angles[:2])
