"""``aohm apply FILM --command NAME --range A B --falloff N -o OUT``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aohm.cli import main
from aohm.io.film import load_film, save_film
from aohm.motion.layer import falloff_weights
from aohm.model.film import Film


@pytest.fixture(autouse=True)
def no_user_file(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))


@pytest.fixture
def dense(skeleton, tmp_path):
    n = 40
    film = Film(
        skeleton,
        np.broadcast_to(skeleton.rest_root(), (n, 3)),
        np.broadcast_to(skeleton.rest_state, (n, len(skeleton), 3)),
    )
    path = tmp_path / "dense.film"
    save_film(film, path)
    return path


def test_bow_layered_over_a_range_blends_in_and_out(dense, tmp_path, capsys):
    out = tmp_path / "bowed.film"
    assert (
        main(
            ["apply", str(dense), "--command", "BOW", "--range", "15", "20", "--falloff", "5", "-o", str(out), "--json"]
        )
        == 0
    )
    rep = json.loads(capsys.readouterr().out)
    assert rep["layer"]["frames"] == list(range(10, 26)) and rep["frame"] == 15
    before, after = load_film(dense), load_film(out)
    delta = after.angles - before.angles
    full = delta[14]  # frame 15: the whole bow
    assert np.abs(full).max() > 1.0
    w = falloff_weights(40, 15, 20, 5)
    np.testing.assert_allclose(delta, w[:, None, None] * full[None], atol=1e-9)
    np.testing.assert_allclose(rep["layer"]["weights"], w[9:25])


def test_the_message_says_what_was_layered(dense, tmp_path, capsys):
    out = tmp_path / "bowed.film"
    assert main(["apply", str(dense), "--command", "BOW", "--range", "5", "8", "--falloff", "2", "-o", str(out)]) == 0
    assert "layered over frames 5-8, blending over 2 frames either side (8 frames changed)" in capsys.readouterr().out


@pytest.mark.parametrize(
    "args",
    [
        ["--range", "0", "5"],
        ["--range", "30", "41"],
        ["--range", "9", "3"],
        ["--range", "3", "9", "--falloff", "-2"],
        ["--falloff", "3"],
        ["--range", "3", "9", "--append"],
    ],
)
def test_a_bad_range_is_one_line_exit_2_and_nothing_written(dense, tmp_path, capsys, args):
    out = tmp_path / "never.film"
    assert main(["apply", str(dense), "--command", "BOW", *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("aohm: ")
    assert not out.exists()
