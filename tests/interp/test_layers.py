"""Animation layers over live keys: composing, removing, muting, weights, key edits
beneath a layer, and the file."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from aohm.interp import live
from aohm.interp.layers import edit_offsets, layer_of_edit, rotation_vectors, set_layers, vector_rotations
from aohm.io.film import film_text, parse_film
from aohm.kinematics.fk import forward_film
from aohm.model.film import Film
from aohm.model.layer_blend import turning
from aohm.model.pose import random_in_limit_states
from aohm.model.rotation import joint_rotation

CM = 1e-9
SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def keyed_film(skeleton, seed: int, keys: int = 4, gap: int = 6) -> Film:
    rng = np.random.default_rng(seed)
    angles = random_in_limit_states(skeleton, keys, rng, 40)
    roots = skeleton.rest_root() + rng.normal(scale=5.0, size=(keys, 3))
    film, _ = live.interpolate(Film(skeleton, roots, angles, np.ones(keys, bool)), gap)
    return film


def an_edit(skeleton, film, frame, seed, joints=("RSHOULDER", "LELBOW", "NECK")):
    rng = np.random.default_rng(seed)
    before = film.load_frame(frame)
    after = before.copy()
    other = random_in_limit_states(skeleton, 1, rng, 40)[0]
    for name in joints:
        j = skeleton.index[name]
        after.angles[j] = other[j]
    after.root = after.root + rng.normal(scale=3.0, size=3)
    return before, after


def positions(film):
    return forward_film(film).positions


def layered(film, *layers):
    out = film.copy()
    set_layers(out, (*(out.layers or ()), *layers))
    return out


layer_args = st.fixed_dictionaries(
    {
        "seed": st.integers(0, 2**31 - 1),
        "first": st.integers(1, 19),
        "length": st.integers(0, 10),
        "falloff": st.integers(0, 6),
        "weight": st.floats(0.0, 1.0),
        "blend": st.sampled_from(["additive", "override"]),
    }
)


def make_layer(skeleton, film, name, a):
    first = a["first"]
    last = min(first + a["length"], len(film))
    frame = (first + last) // 2
    before, after = an_edit(skeleton, film, frame, a["seed"])
    return layer_of_edit(film, name, before, after, frame, first, last, a["falloff"], a["weight"], a["blend"])


def test_rotation_vectors_and_matrices_are_inverse(skeleton):
    rng = np.random.default_rng(3)
    v = rng.normal(size=(200, 3))
    v *= (rng.uniform(0, np.pi - 1e-6, 200) / np.linalg.norm(v, axis=1))[:, None]
    v[:5] *= 1e-9  # small angles too
    np.testing.assert_allclose(rotation_vectors(vector_rotations(v)), v, atol=1e-12)


def test_an_additive_offset_turns_the_edited_frame_into_the_edit(skeleton):
    film = keyed_film(skeleton, 1)
    before, after = an_edit(skeleton, film, 10, 7)
    out = layered(film, layer_of_edit(film, "arm", before, after, 10, 8, 12, 3))
    want = film.copy()
    want.roots[9], want.angles[9] = after.root, after.angles
    np.testing.assert_allclose(positions(out)[9], positions(want)[9], atol=CM)
    # outside the range and its falloff the frames are the film's to the bit
    assert np.array_equal(out.angles[:4], film.angles[:4]) and np.array_equal(out.angles[15:], film.angles[15:])


def test_offsets_compose_in_the_joints_own_frame(skeleton):
    """R = R_base · ΔR: the offset from the edit, applied to another frame's state."""
    film = keyed_film(skeleton, 2)
    before, after = an_edit(skeleton, film, 10, 8)
    d = edit_offsets(skeleton, before.angles, after.angles)
    out = layered(film, layer_of_edit(film, "arm", before, after, 10, 5, 15, 0))
    j = skeleton.index["RSHOULDER"]
    for f in (5, 12, 15):
        want = joint_rotation(skeleton, j, film.angles[f - 1, j]) @ vector_rotations(np.radians(d[j]))
        np.testing.assert_allclose(joint_rotation(skeleton, j, out.angles[f - 1, j]), want, atol=1e-12)
    np.testing.assert_allclose(out.roots[11] - film.roots[11], after.root - before.root, atol=1e-12)


@SETTINGS
@given(a=layer_args, b=layer_args, seed=st.integers(0, 1000))
def test_removing_or_muting_a_layer_restores_the_film(skeleton, a, b, seed):
    film = keyed_film(skeleton, seed)
    lay_a, lay_b = make_layer(skeleton, film, "a", a), make_layer(skeleton, film, "b", b)
    only_a = layered(film, lay_a)
    both = layered(only_a, lay_b)
    removed = both.copy()
    set_layers(removed, (lay_a,))
    assert np.abs(positions(removed) - positions(only_a)).max() <= CM
    muted = both.copy()
    set_layers(muted, (lay_a, lay_b.with_(mute=True)))
    assert np.abs(positions(muted) - positions(only_a)).max() <= CM
    none = both.copy()
    set_layers(none, None)
    assert np.array_equal(none.angles, film.angles) and np.array_equal(none.roots, film.roots)
    assert none.layers is None


@SETTINGS
@given(a=layer_args, seed=st.integers(0, 1000))
def test_weight_zero_equals_no_layer(skeleton, a, seed):
    film = keyed_film(skeleton, seed)
    out = layered(film, make_layer(skeleton, film, "a", a).with_(weight=0.0))
    assert np.array_equal(out.angles, film.angles) and np.array_equal(out.roots, film.roots)


@SETTINGS
@given(a=layer_args, seed=st.integers(0, 1000))
def test_an_override_layer_at_weight_one_is_its_pose_over_its_range(skeleton, a, seed):
    film = keyed_film(skeleton, seed)
    lay = make_layer(skeleton, film, "a", {**a, "blend": "override"}).with_(weight=1.0)
    out = layered(film, lay)
    want = film.copy()
    rows = np.arange(lay.first - 1, lay.last)
    j = lay.joints
    want.angles[np.ix_(rows, np.flatnonzero(j))] = lay.values[0][j]
    if lay.root:
        want.roots[rows] = lay.roots[0]
    assert np.abs(positions(out)[rows] - positions(want)[rows]).max() <= CM


@SETTINGS
@given(a=layer_args, seed=st.integers(0, 1000), split=st.floats(0.0, 1.0))
def test_additive_weights_compose(skeleton, a, seed, split):
    """One offset at weights u and v (two layers) is the same offset at weight u + v."""
    film = keyed_film(skeleton, seed)
    lay = make_layer(skeleton, film, "a", {**a, "blend": "additive"})
    u = lay.weight * split
    two = layered(film, lay.with_(weight=u), lay.with_(name="b", weight=lay.weight - u))
    one = layered(film, lay)
    assert np.abs(positions(two) - positions(one)).max() <= 1e-7


@SETTINGS
@given(a=layer_args, seed=st.integers(0, 1000), key=st.integers(0, 3), edit=st.integers(0, 2**31 - 1))
def test_a_key_edit_under_a_layer_settles_beneath_it(skeleton, a, seed, key, edit):
    """Editing a key under an additive layer edits the base: the frames agree with their keys
    evaluated afresh, the key shows the edit, and with the layer removed the film is the one the
    same base edit makes without any layer."""
    film = keyed_film(skeleton, seed)
    lay = make_layer(skeleton, film, "a", {**a, "blend": "additive"})
    out = layered(film, lay)
    number = film.key_numbers[key]
    _, after = an_edit(skeleton, out, number, edit, joints=("LSHOULDER", "RSHOULDER"))
    out.save_frame(after, number)
    live.settle(out)
    np.testing.assert_allclose(
        positions(out)[number - 1],
        forward_film(Film(skeleton, after.root[None], after.angles[None])).positions[0],
        atol=CM,
    )
    assert live.disagreement(out) is None
    # the same edit beneath, made on the film without the layer
    base_after = out.base_angles[number - 1], out.base_roots[number - 1]
    plain = film.copy()
    pose = plain.load_frame(number)
    pose.angles, pose.root = base_after[0].copy(), base_after[1].copy()
    plain.save_frame(pose, number)
    live.settle(plain)
    set_layers(out, None)
    assert np.abs(positions(out) - positions(plain)).max() <= CM


def test_a_layered_film_round_trips_through_its_file(skeleton, tmp_path):
    film = keyed_film(skeleton, 5)
    a = make_layer(
        skeleton, film, "arm", {"seed": 1, "first": 5, "length": 8, "falloff": 3, "weight": 0.6, "blend": "additive"}
    )
    b = make_layer(
        skeleton, film, "hold", {"seed": 2, "first": 9, "length": 4, "falloff": 2, "weight": 1.0, "blend": "override"}
    )
    out = layered(film, a, b.with_(solo=False, mute=True))
    text = film_text(out)
    assert "begin layer arm" in text and "begin layer-base" in text
    back = parse_film(text, tmp_path / "x.film")
    for name in ("roots", "angles", "base_roots", "base_angles"):
        assert np.array_equal(getattr(back, name), getattr(out, name))
    assert [x.name for x in back.layers] == ["arm", "hold"] and back.layers[1].mute
    assert all(x.same(y) for x, y in zip(back.layers, out.layers))
    assert film_text(back) == text
    assert live.disagreement(back) is None


@pytest.mark.parametrize(
    "bad, says",
    [
        ("range 5 500 falloff 0 weight 1 blend additive mute off solo off", "outside the film"),
        ("range 5 8 falloff 0 weight 2 blend additive mute off solo off", "weight"),
        ("range 5 8 falloff 0 weight 1 blend sideways mute off solo off", "blend"),
    ],
)
def test_a_broken_layer_block_is_refused_on_its_line(skeleton, tmp_path, bad, says):
    from aohm.errors import FormatError

    film = keyed_film(skeleton, 5)
    out = layered(
        film,
        make_layer(
            skeleton,
            film,
            "arm",
            {"seed": 1, "first": 5, "length": 3, "falloff": 0, "weight": 1.0, "blend": "additive"},
        ),
    )
    lines = film_text(out).splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("range "))
    lines[at] = bad
    with pytest.raises(FormatError, match=says) as e:
        parse_film("\n".join(lines) + "\n", tmp_path / "x.film")
    assert e.value.line == at + 1


def test_frames_inserted_or_deleted_before_a_layer_move_it(skeleton):
    film = keyed_film(skeleton, 6)
    lay = make_layer(
        skeleton, film, "arm", {"seed": 1, "first": 10, "length": 4, "falloff": 2, "weight": 1.0, "blend": "additive"}
    )
    out = layered(film, lay)
    shown = out.angles[9:14].copy()
    out.insert_frame(out.load_frame(2), 2)
    live.settle(out)
    assert (out.layers[0].first, out.layers[0].last) == (11, 15)
    out.delete_frames(1, 3)
    live.settle(out)
    assert (out.layers[0].first, out.layers[0].last) == (8, 12)
    assert out.layers[0].key_frames.tolist() == [lay.key_frames[0] - 2]
    assert len(shown) == 5


def test_bake_flattens_the_layers(skeleton):
    film = keyed_film(skeleton, 7)
    out = layered(
        film,
        make_layer(
            skeleton,
            film,
            "arm",
            {"seed": 1, "first": 5, "length": 8, "falloff": 3, "weight": 1.0, "blend": "additive"},
        ),
    )
    flat = live.bake(out)
    assert flat.layers is None and flat.keys.all()
    assert np.array_equal(flat.angles, out.angles) and np.array_equal(flat.roots, out.roots)


def test_interpolating_a_range_of_a_layered_film_keeps_the_layer_over_it(skeleton):
    """Frames joined into a layered film (INTER-POL of a range, a retime, a copy) show the
    layers over their base, and the film agrees with its keys."""
    from aohm.editor.commands import History, InterpolateRange
    from aohm.editor.session import Session

    film = keyed_film(skeleton, 8)
    lay = make_layer(
        skeleton, film, "arm", {"seed": 1, "first": 6, "length": 10, "falloff": 3, "weight": 1.0, "blend": "additive"}
    )
    s = Session(layered(film, lay))
    History().push(InterpolateRange(s, 9, "slerp", 1, 13))
    out = s.film
    assert out.layers is not None and out.layers[0].name == "arm"
    assert live.disagreement(out) is None
    fresh = out.copy()
    set_layers(fresh, None)
    set_layers(fresh, out.layers)
    assert np.abs(positions(fresh) - positions(out)).max() <= CM


def test_deleting_the_frame_of_a_layers_only_key_takes_the_layer_off(skeleton):
    film = keyed_film(skeleton, 9)
    a = make_layer(
        skeleton, film, "a", {"seed": 1, "first": 5, "length": 6, "falloff": 2, "weight": 1.0, "blend": "additive"}
    )
    b = make_layer(
        skeleton, film, "b", {"seed": 2, "first": 12, "length": 4, "falloff": 2, "weight": 1.0, "blend": "additive"}
    )
    out = layered(film, a, b)
    only_b = layered(film, b)
    k = int(a.key_frames[0]) + 1
    out.delete_frames(k)
    only_b.delete_frames(k)
    live.settle(out)
    live.settle(only_b)
    assert [x.name for x in out.layers] == ["b"]
    assert np.abs(positions(out) - positions(only_b)).max() <= CM


def test_a_frame_inserted_under_a_layer_shows_the_pose_given(skeleton):
    film = keyed_film(skeleton, 10)
    out = layered(
        film,
        make_layer(
            skeleton, film, "a", {"seed": 1, "first": 5, "length": 10, "falloff": 2, "weight": 0.8, "blend": "additive"}
        ),
    )
    pose = out.load_frame(9)
    out.insert_frame(pose, 10)
    live.settle(out)
    assert np.abs(out.angles[9] - pose.angles).max() <= 1e-9 and np.array_equal(out.roots[9], pose.root)
    assert live.disagreement(out) is None


@SETTINGS
@given(
    a=layer_args,
    seed=st.integers(0, 1000),
    key=st.integers(0, 3),
    edit=st.integers(0, 2**31 - 1),
    weight=st.floats(0.05, 0.9),
)
def test_a_key_edit_under_a_partial_override_shows_the_edit(skeleton, a, seed, key, edit, weight):
    """Under an override layer below full weight the base beneath an edited key is found in
    closed form: the key shows the edit and the film agrees with its keys."""
    film = keyed_film(skeleton, seed)
    lay = make_layer(skeleton, film, "a", {**a, "blend": "override"}).with_(weight=weight)
    out = layered(film, lay)
    number = film.key_numbers[key]
    _, after = an_edit(skeleton, out, number, edit, joints=("LSHOULDER", "RSHOULDER", "RELBOW"))
    # a state the override can show: within (1 − w)·180° of the layer's (slerp from any base)
    w = lay.envelope(np.array([number - 1]))[0]
    for j in np.flatnonzero(lay.joints & turning(skeleton)):
        rel = joint_rotation(skeleton, j, lay.values[0, j]).T @ joint_rotation(skeleton, j, after.angles[j])
        assume(np.linalg.norm(rotation_vectors(rel)) < 0.95 * (1.0 - w) * np.pi)
    out.save_frame(after, number)
    live.settle(out)
    np.testing.assert_allclose(
        positions(out)[number - 1],
        forward_film(Film(skeleton, after.root[None], after.angles[None])).positions[0],
        atol=1e-7,
    )
    assert live.disagreement(out) is None
