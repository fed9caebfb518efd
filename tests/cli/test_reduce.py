"""``aohm reduce IN OUT --tolerance CM [--mode M]``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aohm.cli import main
from aohm.interp import inbetween
from aohm.io.bvh_export import save_bvh
from aohm.io.film import load_film
from aohm.kinematics.fk import forward
from aohm.model.film import Film


def positions(film):
    p = forward(film.skeleton, film.roots, film.angles)
    return np.concatenate([p.positions, p.effectors], axis=1)


@pytest.fixture
def capture(skeleton, tmp_path):
    """A 61-frame capture made from 4 poses (every frame a key, as BVH reads back)."""
    rng = np.random.default_rng(7)
    keys = skeleton.rest_state + rng.uniform(-15, 15, (4, len(skeleton), 3)) * skeleton.free
    made, _ = inbetween(Film(skeleton, np.broadcast_to(skeleton.rest_root(), (4, 3)), keys), 19, stage2=False)
    path = tmp_path / "capture.bvh"
    save_bvh(made, path)
    return path


def test_reduce_writes_few_keys_whose_inbetweens_give_the_capture_back(capture, tmp_path, capsys):
    from aohm.io.bvh import load_bvh

    out = tmp_path / "reduced.film"
    assert main(["reduce", str(capture), str(out), "--tolerance", "0.5"]) == 0
    text = capsys.readouterr().out
    film, truth = load_film(out), load_bvh(capture)
    kept = int(film.keys.sum())
    assert f"{kept} key-frames kept of 61 frames" in text and "worst error" in text
    assert kept < 61
    again, _ = inbetween(film, None)
    assert np.linalg.norm(positions(again) - positions(truth), axis=-1).max() <= 0.5 + 1e-9


def test_reduce_json_names_the_keys_and_the_worst_error(capture, tmp_path, capsys):
    out = tmp_path / "reduced.film"
    assert main(["reduce", str(capture), str(out), "-t", "1", "--mode", "linear", "--no-stage2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    film = load_film(out)
    assert report["key_frames"] == film.key_numbers and report["keys"] == len(film.key_numbers)
    assert report["mode"] == "linear" and report["stage2"] is False
    assert 0 <= report["worst_cm"] <= 1.0 and report["frames"] == 61


@pytest.mark.parametrize(
    "args",
    [
        ["--tolerance", "0"],
        ["--tolerance", "-2"],
        ["--tolerance", "nan"],
        ["--tolerance", "inf"],
        ["--tolerance", "1", "--scale", "0"],
        ["--tolerance", "1", "--scale", "-1"],
        ["--tolerance", "1", "--scale", "nan"],
        ["--tolerance", "1", "--mode", "cubic"],
    ],
)
def test_bad_arguments_are_one_line_exit_2_and_nothing_is_written(capture, tmp_path, capsys, args):
    out = tmp_path / "never.film"
    try:
        status = main(["reduce", str(capture), str(out), *args])
    except SystemExit as e:  # argparse's own refusals (a mode not offered)
        status = e.code
    assert status == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("aohm: ") and "Traceback" not in "\n".join(err)
    assert not out.exists()


def test_units_auto_says_which_unit_it_took(capture, tmp_path, capsys):
    out = tmp_path / "reduced.film"
    assert main(["reduce", str(capture), str(out), "-t", "1", "--units", "auto"]) == 0
    assert "units: centimetres (auto: height" in capsys.readouterr().out


def test_a_capture_in_inches_without_units_says_the_tolerance_is_in_its_units(bvh_dir, tmp_path, capsys):
    out = tmp_path / "reduced.film"
    assert main(["reduce", str(bvh_dir / "walk_23joints_xyz.bvh"), str(out), "-t", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["scale"] == 1.0 and "read as inches" in report["units"] and "--units auto" in report["units"]


def test_a_capture_in_centimetres_without_units_says_nothing_of_units(capture, tmp_path, capsys):
    out = tmp_path / "reduced.film"
    assert main(["reduce", str(capture), str(out), "-t", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["units"] is None


def test_no_clamp_chooses_keys_for_unclamped_tangents(capture, tmp_path, capsys):
    from aohm.io.bvh import load_bvh

    out = tmp_path / "reduced.film"
    assert main(["reduce", str(capture), str(out), "-t", "0.5", "--no-clamp", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["clamp"] is False
    again, _ = inbetween(load_film(out), None, clamp=False)
    assert np.linalg.norm(positions(again) - positions(load_bvh(capture)), axis=-1).max() <= 0.5 + 1e-9
