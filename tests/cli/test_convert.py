"""``aohm convert IN OUT`` (film <-> BVH by suffix), and info/pose reading BVH directly."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from aohm.cli import main
from aohm.io.bvh import load_bvh
from aohm.io.film import load_film, save_film
from aohm.io.figure import default_skeleton, load_skeleton
from aohm.kinematics.fk import forward
from aohm.model.film import Film

BVH = Path(__file__).resolve().parents[1] / "io" / "data" / "bvh"


def positions(film):
    return forward(film.skeleton, film.roots, film.angles).positions


def test_bvh_to_film_embeds_the_figure_and_keeps_every_frame(tmp_path, capsys):
    out = tmp_path / "capture.film"
    assert main(["convert", str(BVH / "chain.bvh"), str(out)]) == 0
    assert "3 frames at 30 fps" in capsys.readouterr().out
    assert "figure embedded" in out.read_text()
    film = load_film(out)
    np.testing.assert_array_equal(positions(film), positions(load_bvh(BVH / "chain.bvh")))


def test_film_to_bvh_states_conventions_and_what_is_dropped(tmp_path, capsys):
    sk = default_skeleton()
    rng = np.random.default_rng(0)
    film = Film(sk, sk.rest_root() + rng.uniform(-5, 5, (4, 3)), sk.rest_state + rng.uniform(0, 20, (4, len(sk), 3)))
    src = tmp_path / "dance.film"
    save_film(film, src)
    out = tmp_path / "dance.bvh"
    assert main(["convert", str(src), str(out)]) == 0
    msg = capsys.readouterr().out
    assert "Y up" in msg and "centimetres" in msg and "Zrotation Xrotation Yrotation" in msg
    assert "joint limits" in msg and "motion types" in msg
    back = load_bvh(out)
    np.testing.assert_allclose(positions(back), positions(film), atol=1e-6 * sk.height, rtol=0)


def test_convert_json_reports_notes_of_the_import(tmp_path, capsys):
    out = tmp_path / "p.film"
    assert main(["convert", str(BVH / "two_roots.bvh"), str(out), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["kind"] == "film" and rep["frames"] == 2 and rep["fps"] == 25.0
    assert len(rep["notes"]) == 1 and "2 ROOTs" in rep["notes"][0]


def test_bvh_to_figure_file_writes_its_skeleton(tmp_path):
    out = tmp_path / "capture.file"
    assert main(["convert", str(BVH / "branching.bvh"), str(out)]) == 0
    sk = load_skeleton(out)
    assert sk.names == load_bvh(BVH / "branching.bvh").skeleton.names


def test_figure_file_to_bvh_is_one_frame_in_the_initial_orientation(tmp_path):
    out = tmp_path / "figure.bvh"
    data = Path(__file__).resolve().parents[2] / "data" / "joint.file"
    assert main(["convert", str(data), str(out)]) == 0
    back = load_bvh(out)
    assert len(back) == 1
    np.testing.assert_allclose(positions(back)[0], default_skeleton().rest_positions, atol=1e-6)


@pytest.mark.parametrize("args", [["bad_nan.bvh", "x.film"], ["chain.bvh", "x.txt"], ["missing.bvh", "x.film"]])
def test_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, args):
    src, dst = BVH / args[0], tmp_path / args[1]
    assert main(["convert", str(src), str(dst)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("aohm: ") and "Traceback" not in err
    assert not dst.exists()


def test_a_failed_conversion_leaves_the_existing_output(tmp_path):
    dst = tmp_path / "keep.film"
    dst.write_text("precious")
    assert main(["convert", str(BVH / "bad_truncated_motion.bvh"), str(dst)]) == 2
    assert dst.read_text() == "precious"


def test_info_and_pose_read_bvh_directly(capsys):
    assert main(["info", str(BVH / "chain.bvh"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["kind"] == "bvh" and info["root"] == "Hips" and info["frames"] == 3 and info["fps"] == 30.0
    assert [j["motions"] for j in info["joints"]] == [["spherical", "twist"]] * 3
    assert main(["pose", str(BVH / "chain.bvh"), "--frame", "2", "--json"]) == 0
    pose = json.loads(capsys.readouterr().out)
    assert pose["frame"] == 2 and pose["root"] == [5.0, 91.0, -3.0]
    assert "Head.end" in pose["positions"]


# --- units ---------------------------------------------------------------


def test_convert_units_auto_reads_an_inch_capture_as_inches_and_says_so(tmp_path, capsys):
    from aohm.io.units import scaled_film

    src = tmp_path / "inches.bvh"
    sk = default_skeleton()
    small = scaled_film(Film.single(sk), 1 / 2.54)  # a 1.7 m figure written in inches
    from aohm.io.bvh_export import save_bvh

    save_bvh(small, src)
    out = tmp_path / "cm.film"
    assert main(["convert", str(src), str(out), "--units", "auto"]) == 0
    assert "units: inches (auto:" in capsys.readouterr().out
    film = load_film(out)
    assert film.skeleton.height == pytest.approx(sk.height, rel=1e-6)
    np.testing.assert_allclose(positions(film), 2.54 * positions(load_bvh(src)), atol=1e-6)


@pytest.mark.parametrize("scale", ["0", "-2", "nan", "inf", "-inf", "abc"])
def test_convert_refuses_a_bad_scale_in_one_line_and_writes_nothing(tmp_path, capsys, scale):
    out = tmp_path / "never.film"
    assert main(["convert", str(BVH / "chain.bvh"), str(out), f"--scale={scale}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("aohm: ") and "scale" in err[0]
    assert not out.exists()


def test_convert_scale_multiplies_every_length(tmp_path):
    out = tmp_path / "big.film"
    assert main(["convert", str(BVH / "chain.bvh"), str(out), "--scale", "3"]) == 0
    np.testing.assert_allclose(positions(load_film(out)), 3 * positions(load_bvh(BVH / "chain.bvh")), atol=1e-9)


def test_a_scaled_bvh_export_does_not_say_centimetres(tmp_path, capsys):
    out = tmp_path / "s.bvh"
    assert main(["convert", str(BVH / "chain.bvh"), str(out), "--scale", "0.3937"]) == 0
    said = capsys.readouterr().out
    assert "centimetres × 0.3937 (--scale)" in said and "Y up, centimetres" not in said
    assert main(["convert", str(BVH / "chain.bvh"), str(out), "--units", "in"]) == 0  # converted to cm
    assert "Y up, centimetres," in capsys.readouterr().out
