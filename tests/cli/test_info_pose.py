import json
import subprocess
import sys

import numpy as np
import pytest

from aohm import DATA_DIR, FILMS_DIR
from aohm.cli import main


def run_cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_info_json_lists_the_18_joints_with_motion_types(capsys):
    code, out, _ = run_cli(capsys, "info", str(DATA_DIR / "joint.file"), "--json")
    info = json.loads(out)
    assert code == 0 and info["kind"] == "skeleton" and info["root"] == "WAIST"
    assert len(info["joints"]) == 18 and info["frames"] == 1 and info["keys"] == [1]
    by_name = {j["name"]: j for j in info["joints"]}
    assert by_name["LELBOW"]["motions"] == ["flexion", "twist"] and by_name["LELBOW"]["parent"] == "LSHOULDER"
    assert by_name["WAIST"]["parent"] is None


def test_pose_json_of_the_demo_film(capsys):
    code, out, _ = run_cli(capsys, "pose", str(FILMS_DIR / "wave.film"), "--frame", "2", "--json")
    rep = json.loads(out)
    assert code == 0 and rep["frame"] == 2
    assert set(rep["positions"]) >= {"WAIST", "RWRIST", "RWRIST.end", "NECK.end"}
    assert len(rep["states"]) == 18 and len(rep["root"]) == 3
    # the demo waves the right arm: the right wrist is raised above the shoulder
    assert rep["positions"]["RWRIST"][1] > rep["positions"]["RSHOULDER"][1]


def test_pose_of_a_skeleton_file_is_the_initial_orientation(capsys):
    code, out, _ = run_cli(capsys, "pose", str(DATA_DIR / "joint.file"), "--json")
    rep = json.loads(out)
    assert np.allclose(rep["positions"]["LWRIST"], [18, 86, 0])


@pytest.mark.parametrize(
    "args,part",
    [
        (["pose", str(FILMS_DIR / "wave.film"), "--frame", "99"], "frame 99 does not exist"),
        (["info", "missing.film"], "missing.film"),
        (["info", "notes.txt"], "unknown file kind"),
        (["pose", str(DATA_DIR / "joint.file"), "--frame", "x"], "invalid int"),
    ],
)
def test_bad_arguments_exit_2_with_a_message(capsys, args, part):
    with_exit = None
    try:
        code, _, err = run_cli(capsys, *args)
    except SystemExit as e:  # argparse's own refusals
        code, err = e.code, capsys.readouterr().err
        with_exit = True
    assert code == 2 and part in err, (err, with_exit)


def test_a_malformed_film_exits_2_with_file_and_line_and_no_traceback(tmp_path):
    bad = tmp_path / "bad.film"
    text = (FILMS_DIR / "wave.film").read_text().replace("frames 5", "frames 1000000000000")
    bad.write_text(text)
    r = subprocess.run([sys.executable, "-m", "aohm", "info", str(bad)], capture_output=True, text=True)
    assert r.returncode == 2
    assert f"{bad}:5:" in r.stderr and "Traceback" not in r.stderr


def test_pose_of_a_capture_with_sliding_hips_gives_the_captured_positions(capsys):
    """`aohm pose` on a capture whose hips carry the position channels (under a still Root)."""
    import json
    from pathlib import Path

    from aohm.cli import main

    path = Path(__file__).parents[1] / "io" / "data" / "bvh" / "hips_below_still_root.bvh"
    assert main(["pose", str(path), "--frame", "3", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    # frame 3 of the file: the Root still, Hips channels (21, 95, -10) replacing its OFFSET
    assert rep["positions"]["Root"] == [0.0, 0.0, 0.0]
    assert [round(v, 9) for v in rep["positions"]["Hips"]] == [21.0, 95.0, -10.0]
    assert [round(v, 9) for v in rep["shifts"]["Hips"]] == [20.0, 4.0, -12.0]
    assert set(rep["shifts"]) == {"Hips", "Spine"}


def test_info_of_a_capture_in_inches_says_which_unit_its_height_looks_like(tmp_path, capsys):
    from aohm.io.bvh_export import save_bvh
    from aohm.io.figure import default_skeleton
    from aohm.io.units import scaled_film
    from aohm.model.film import Film

    film = Film.single(default_skeleton())
    save_bvh(scaled_film(film, 1 / 2.54), tmp_path / "inches.bvh")
    save_bvh(film, tmp_path / "cm.bvh")
    code, out, _ = run_cli(capsys, "info", str(tmp_path / "inches.bvh"))
    assert code == 0 and "look like inches (175.0 cm: aohm convert --units in)" in out.splitlines()[0]
    code, out, _ = run_cli(capsys, "info", str(tmp_path / "inches.bvh"), "--json")
    assert json.loads(out)["unit"] == "in"
    code, out, _ = run_cli(capsys, "info", str(tmp_path / "cm.bvh"))
    assert out.splitlines()[0].endswith("height 175.0 cm")
    code, out, _ = run_cli(capsys, "info", "--json")
    assert json.loads(out)["unit"] == "cm"
