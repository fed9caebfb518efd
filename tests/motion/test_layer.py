"""A pose edit layered over a range with a falloff: it blends in and out
without a pop, the range gets the whole change, frames outside are untouched."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.pose import Pose
from aohm.motion.layer import LayerError, falloff_weights, layer_edit


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 80), st.data())
def test_the_weights_are_one_on_the_range_zero_beyond_and_ease_without_a_jump(n, data):
    first = data.draw(st.integers(1, n))
    last = data.draw(st.integers(first, n))
    falloff = data.draw(st.integers(0, 30))
    w = falloff_weights(n, first, last, falloff)
    f = np.arange(1, n + 1)
    d = np.maximum(first - f, f - last)
    assert (w[(f >= first) & (f <= last)] == 1.0).all()
    assert (w[d > falloff] == 0.0).all()
    assert ((0 <= w) & (w <= 1)).all()
    # monotone in the distance from the range, and no step larger than the ease's steepest
    # slope (π/2 per falloff+1 frames): the cosine ease sampled at whole frames
    inside = (d >= 1) & (d <= falloff)
    np.testing.assert_allclose(w[inside], 0.5 * (1 + np.cos(np.pi * d[inside] / (falloff + 1))))
    assert np.abs(np.diff(w)).max(initial=0.0) <= np.pi / (2 * (falloff + 1)) + 1e-12


def capture(skeleton, n=60, seed=3):
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 2 * np.pi, n)[:, None, None]
    angles = skeleton.rest_state + 5.0 * np.sin(t + rng.uniform(0, 6, (1, len(skeleton), 3))) * skeleton.free
    roots = skeleton.rest_root() + np.c_[np.zeros(n), np.zeros(n), np.linspace(0, 100, n)]
    return Film(skeleton, roots, angles)


def test_the_range_gets_the_whole_change_and_the_edges_blend(skeleton):
    film = capture(skeleton)
    before = film.load_frame(20)
    j = skeleton.joint_index("RELBOW")
    after = Pose(before.root + [0, 0, 3.0], before.angles.copy())
    after.angles[j, 0] += 20.0
    out = layer_edit(film, before, after, 20, 30, 8)
    delta = out.film.angles - film.angles
    np.testing.assert_allclose(delta[19:30, j, 0], 20.0)  # frames 20-30
    np.testing.assert_allclose(out.film.roots[19:30] - film.roots[19:30], [[0, 0, 3.0]] * 11)
    assert np.abs(delta[:11]).max() == 0 and np.abs(delta[39:]).max() == 0  # beyond 8 frames
    others = np.ones(len(skeleton), bool)
    others[j] = False
    assert np.abs(delta[:, others]).max() == 0  # only what the edit moved
    # no pop: frame to frame, the layer adds at most its steepest ease step to the motion
    step_layer = np.abs(np.diff(delta[:, j, 0]))
    assert step_layer.max() <= 20.0 * np.pi / (2 * 9) + 1e-9
    assert out.changed_frames == list(range(12, 39))
    assert out.film.keys[11:38].all()

    # the wrist follows smoothly: its largest frame-to-frame move grows by less than a hard edit's
    def wrist_steps(f):
        p = forward(skeleton, f.roots, f.angles).positions[:, skeleton.joint_index("RWRIST")]
        return np.linalg.norm(np.diff(p, axis=0), axis=1).max()

    hard = film.copy()
    hard.angles[19:30, j, 0] += 20.0
    assert wrist_steps(out.film) < 0.5 * wrist_steps(hard)


def test_a_layer_is_kept_inside_the_joint_limits(skeleton):
    from aohm.interp import inbetween
    from tests.interp.helpers import in_limit_states

    keys = in_limit_states(skeleton, np.random.default_rng(5), 3, spread=20.0)
    made, _ = inbetween(Film(skeleton, np.broadcast_to(skeleton.rest_root(), (3, 3)), keys), 9, stage2=False)
    film = Film(skeleton, made.roots, made.angles)
    before = film.load_frame(10)
    j = skeleton.joint_index("RKNEE")
    after = Pose(before.root, before.angles.copy())
    after.angles[j, 0] += 400.0  # far past any knee
    out = layer_edit(film, before, after, 5, 15, 3)
    from aohm.model.pose import limit_mask

    assert limit_mask(skeleton, out.film.angles).all()
    assert out.corrected and all(name == "RKNEE" for _, name in out.corrected)


@pytest.mark.parametrize("first, last, falloff", [(0, 5, 2), (5, 4, 2), (1, 61, 0), (3, 5, -1), (1.5, 3, 1)])
def test_a_range_outside_the_film_or_a_negative_falloff_is_refused(skeleton, first, last, falloff):
    film = capture(skeleton)
    with pytest.raises(LayerError):
        layer_edit(film, film.load_frame(1), film.load_frame(2), first, last, falloff)
