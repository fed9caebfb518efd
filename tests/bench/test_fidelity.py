"""The fidelity bench's yardstick: its own composition agrees with forward kinematics, and its
slerp baseline passes through the keys."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.bench import fidelity
from aohm.kinematics.fk import forward, local_rotations


def test_the_independent_composition_and_the_baseline(bvh_dir):
    pytest.importorskip("scipy")
    from aohm.io.bvh import load_bvh

    film = load_bvh(bvh_dir / "mocapbank_19joints.bvh")
    sk = film.skeleton
    part = film.frames(range(1, 62))
    truth = forward(sk, part.roots, part.angles).positions
    mine = fidelity.compose(sk, part.roots, local_rotations(sk, part.angles))
    np.testing.assert_allclose(mine, truth, atol=1e-9)
    base = fidelity.baseline(sk, part, 15)
    np.testing.assert_allclose(base[::15], truth[::15], atol=1e-9)
    assert np.abs(base - truth).max() > 0.01  # and it is not the capture itself
    eb, r = fidelity.ratios(part, 15, ("slerp",))
    assert eb > 0 and r["slerp"] == pytest.approx(1.0, abs=0.35)


def test_the_noisy_variant_jitters_every_rotation_channel_and_nothing_else(bvh_dir):
    from aohm.io.bvh_parse import parse_bvh
    from aohm.io.text import read_text

    path = bvh_dir / "walk_23joints_xyz.bvh"
    capture = parse_bvh(read_text(path), path)
    jittered = fidelity.noisy(capture)
    rotation = np.zeros(capture.motion.shape[1], bool)
    for j in capture.joints:
        for c, name in enumerate(j.channels):
            rotation[j.first_column + c] = name.lower().endswith("rotation")
    change = jittered.motion - capture.motion
    assert rotation.sum() == 3 * len(capture.joints)  # this file rotates every joint
    assert np.all(change[:, ~rotation] == 0)  # positions untouched
    assert np.std(change[:, rotation]) == pytest.approx(fidelity.NOISE_DEGREES, rel=0.02)
    # independent: neighbouring frames and channels are uncorrelated
    assert abs(np.corrcoef(change[1:, rotation].ravel(), change[:-1, rotation].ravel())[0, 1]) < 0.02
    np.testing.assert_array_equal(fidelity.noisy(capture).motion, jittered.motion)  # seeded


def test_the_fast_variant_keeps_every_other_frame_at_twice_the_frame_time(bvh_dir):
    films = fidelity.variants(bvh_dir / "mocapbank_19joints.bvh")
    clean, _ = films["as captured"]
    fast, _ = films["2× fast"]
    assert len(fast) == (len(clean) + 1) // 2
    assert fast.fps == pytest.approx(clean.fps / 2)
    np.testing.assert_allclose(fast.angles, clean.angles[::2], atol=1e-9)
    np.testing.assert_allclose(fast.roots, clean.roots[::2], atol=1e-9)


@pytest.mark.parametrize("k", [5, 15])
def test_no_interpolator_through_noisy_keys_beats_the_noise_floor(bvh_dir, k):
    pytest.importorskip("scipy")
    films = fidelity.variants(bvh_dir / "mocapbank_19joints.bvh")
    noisy_film, clean = films["1.5° noise"]
    eb, r = fidelity.ratios(noisy_film, k, ("linear", "slerp", "spline"))
    floor, keyed = fidelity.noisy_figures(noisy_film, clean, k, eb)
    assert 0 < floor < 1
    assert all(v >= floor for v in r.values())
    assert keyed >= floor  # noise-free keys still face the inbetweens' noise


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(-50, 50), min_size=3, max_size=3),
    st.lists(st.lists(st.floats(-5, 5), min_size=3, max_size=3), min_size=1, max_size=20),
)
def test_the_floors_inequality(a, noise):
    """E|a + n| ≥ E|n| for noise symmetric about 0 (each n with its −n), whatever a is: the
    reason the noise floor bounds every interpolator that does not see the inbetween frames."""
    a, n = np.array(a), np.array(noise)
    n = np.concatenate([n, -n])
    assert np.linalg.norm(a + n, axis=1).mean() >= np.linalg.norm(n, axis=1).mean() - 1e-9
