"""``aohm walk [--steps N --step-length CM --step-height CM --cadence SPM] -o OUT``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aohm.cli import main
from aohm.io.film import load_film
from aohm.kinematics.fk import forward
from aohm.model.pose import limit_mask


def test_walk_writes_a_playing_film_with_keys_at_cadence_times(tmp_path, capsys):
    out = tmp_path / "walk.film"
    assert main(["walk", "--steps", "4", "--step-length", "60", "--cadence", "100", "-o", str(out), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    film = load_film(out)
    assert len(film) == 61 and film.key_numbers == rep["keys"] and rep["keys"][::4] == [1, 16, 31, 46, 61]
    assert rep["advance"] == pytest.approx(240, rel=0.02)
    assert limit_mask(film.skeleton, film.angles).all()
    posed = forward(film.skeleton, film.roots, film.angles)
    keys = np.array(film.key_numbers) - 1
    assert posed.effectors[keys, :, 1].min() > -1e-6  # no key-frame puts a foot through the ground
    # inbetweens interpolate angles: as the toe leaves the ground it may dip by about a millimetre
    assert posed.effectors[:, :, 1].min() > -0.2


def test_keys_only_and_parameters(tmp_path, capsys):
    out = tmp_path / "k.film"
    assert (
        main(["walk", "--steps", "2", "--step-length", "50", "--step-height", "8", "--keys-only", "-o", str(out)]) == 0
    )
    assert "2 steps of 50 cm" in capsys.readouterr().out
    film = load_film(out)
    assert len(film) == 9 and all(film.keys)
    assert np.linalg.norm(film.roots[-1] - film.roots[0]) == pytest.approx(100)


@pytest.mark.parametrize("args", [["--steps", "0"], ["--step-length", "200"], ["--cadence", "-5"]])
def test_impossible_walks_exit_2_with_a_message(tmp_path, capsys, args):
    out = tmp_path / "no.film"
    assert main(["walk", *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("aohm: ") and "Traceback" not in err
    assert not out.exists()


def test_a_walk_from_a_film_of_another_figure_keeps_that_figure(tmp_path, capsys):
    from pathlib import Path

    from aohm import DATA_DIR
    from aohm.io.film import load_film, save_film
    from aohm.io.registry import load_any

    # the built-in figure, copied to a file of its own: the walk must name that file, not 'default'
    fig = tmp_path / "fig" / "joint.file"
    fig.parent.mkdir()
    for name in ("joint.file", "seg.file", "joint.name"):
        (fig.parent / name).write_text((DATA_DIR / name).read_text())
    start = tmp_path / "start.film"
    save_film(load_any(fig), start)
    out = tmp_path / "w.film"
    assert main(["walk", "--steps", "1", "--from", str(start), "-o", str(out)]) == 0
    assert "figure fig/joint.file" in out.read_text()
    assert Path(load_film(out).figure) == fig.resolve()
