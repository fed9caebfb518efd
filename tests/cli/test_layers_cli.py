"""``aohm apply ... --layer NAME``, ``aohm layers`` and ``aohm bake`` of layers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aohm.cli import main
from aohm.io.film import load_film, save_film
from aohm.kinematics.fk import forward_film
from aohm.motion.walk import walk


@pytest.fixture(autouse=True)
def no_user_file(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))


@pytest.fixture
def walking(skeleton, tmp_path):
    path = tmp_path / "walk.film"
    save_film(walk(skeleton, steps=4), path)
    return path


def layer(src, out, *extra, command="RAISE-ARMS", name="arms", rng=("10", "40")):
    return main(
        ["apply", str(src), "-c", command, "--range", *rng, "--falloff", "5", "--layer", name, *extra, "-o", str(out)]
    )


def test_a_layer_added_and_removed_gives_the_film_back_exactly(walking, tmp_path, capsys):
    a, b, c = tmp_path / "a.film", tmp_path / "b.film", tmp_path / "c.film"
    assert layer(walking, a) == 0
    assert layer(a, b, "--weight", "0.5", command="BOW", name="bow", rng=("20", "30")) == 0
    films = {p: load_film(p) for p in (walking, a, b)}
    assert np.abs(forward_film(films[a]).positions - forward_film(films[walking]).positions).max() > 1.0
    assert main(["layers", str(b), "--remove", "bow", "-o", str(c)]) == 0
    back = load_film(c)
    assert np.array_equal(back.angles, films[a].angles) and np.array_equal(back.roots, films[a].roots)
    assert main(["layers", str(c), "--remove", "arms", "-o", str(c)]) == 0
    back = load_film(c)
    assert back.layers is None and back.key_numbers == films[walking].key_numbers
    assert np.abs(forward_film(back).positions - forward_film(films[walking]).positions).max() <= 1e-9


def test_layers_are_listed_and_changed(walking, tmp_path, capsys):
    a = tmp_path / "a.film"
    assert layer(walking, a) == 0
    capsys.readouterr()
    assert main(["layers", str(a), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["layers"]
    assert [r["name"] for r in rows] == ["arms"] and rows[0]["range"] == [10, 40] and rows[0]["falloff"] == 5
    assert rows[0]["weight"] == 1.0 and rows[0]["blend"] == "additive" and rows[0]["keys"] == [10]
    for args, check in (
        (["--weight", "arms", "0.25"], lambda x: x.weight == 0.25),
        (["--mute", "arms"], lambda x: x.mute),
        (["--solo", "arms"], lambda x: x.solo),
        (["--rename", "arms", "reach"], lambda x: x.name == "reach"),
    ):
        out = tmp_path / "changed.film"
        assert main(["layers", str(a), *args, "-o", str(out)]) == 0
        assert check(load_film(out).layers[0])
    muted = tmp_path / "m.film"
    assert main(["layers", str(a), "--mute", "arms", "-o", str(muted)]) == 0
    m, w = load_film(muted), load_film(walking)
    assert np.abs(forward_film(m).positions - forward_film(w).positions).max() <= 1e-9
    assert main(["layers", str(muted), "--unmute", "arms", "-o", str(muted)]) == 0
    assert np.array_equal(load_film(muted).angles, load_film(a).angles)


def test_bake_flattens_the_layers_into_keys(walking, tmp_path):
    a, baked = tmp_path / "a.film", tmp_path / "baked.film"
    assert layer(walking, a) == 0
    assert main(["bake", str(a), "-o", str(baked)]) == 0
    f, g = load_film(a), load_film(baked)
    assert g.layers is None and g.keys.all() and np.array_equal(g.angles, f.angles)


@pytest.mark.parametrize(
    "args",
    [
        ["layers", "{a}", "--weight", "arms", "1.5", "-o", "{out}"],
        ["layers", "{a}", "--weight", "arms", "nan", "-o", "{out}"],
        ["layers", "{a}", "--weight", "arms", "-0.1", "-o", "{out}"],
        ["layers", "{a}", "--remove", "legs", "-o", "{out}"],
        ["layers", "{a}", "--mute", "legs", "-o", "{out}"],
        ["layers", "{a}", "--rename", "arms", "a b", "-o", "{out}"],
        ["apply", "{a}", "-c", "BOW", "--range", "5", "9", "--layer", "arms", "-o", "{out}"],
        ["apply", "{a}", "-c", "BOW", "--range", "5", "99", "--layer", "x", "-o", "{out}"],
        ["apply", "{a}", "-c", "BOW", "--layer", "x", "-o", "{out}"],
        ["apply", "{a}", "-c", "BOW", "--range", "5", "9", "--layer", "x", "--weight", "inf", "-o", "{out}"],
    ],
)
def test_bad_layer_input_is_one_line_exit_2_and_nothing_written(walking, tmp_path, capsys, args):
    a, out = tmp_path / "a.film", tmp_path / "never.film"
    assert layer(walking, a) == 0
    capsys.readouterr()
    assert main([x.format(a=a, out=out) for x in args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("aohm: ")
    assert not out.exists()


def test_interpolating_a_layered_film_inbetweens_the_keys_beneath_and_keeps_the_layer(walking, tmp_path):
    a, out, plain = tmp_path / "a.film", tmp_path / "int.film", tmp_path / "plain.film"
    assert layer(walking, a) == 0
    assert main(["interpolate", str(a), "--inbetweens", "4", "-o", str(out)]) == 0
    assert main(["interpolate", str(walking), "--inbetweens", "4", "-o", str(plain)]) == 0
    got = load_film(out)
    assert [x.name for x in got.layers] == ["arms"]
    assert np.array_equal(got.base_angles, load_film(plain).angles)


def test_reducing_a_layered_capture_reduces_the_keys_beneath_and_keeps_the_layer(walking, tmp_path):
    dense, a, out = tmp_path / "dense.film", tmp_path / "a.film", tmp_path / "red.film"
    assert main(["bake", str(walking), "-o", str(dense)]) == 0
    assert layer(dense, a) == 0
    assert main(["reduce", str(a), str(out), "--tolerance", "0.5"]) == 0
    got, before = load_film(out), load_film(a)
    assert [x.name for x in got.layers] == ["arms"] and len(got.key_numbers) < len(before.key_numbers)
    # the layer still comes off: what is left is the reduced base
    bare = tmp_path / "bare.film"
    assert main(["layers", str(out), "--remove", "arms", "-o", str(bare)]) == 0
    moved = forward_film(load_film(bare)).positions - forward_film(load_film(dense)).positions
    assert np.abs(moved).max() <= 0.5 + 1e-9
