"""``aohm interpolate``: new inbetweens written to OUT, reports, clear errors, input untouched."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aohm.cli import main
from aohm.io.film import load_film, save_film
from aohm.model.film import Film


def _keys(skeleton, tmp_path, count=3):
    a = np.broadcast_to(skeleton.rest_state, (count, len(skeleton), 3)).copy()
    a[1:, skeleton.index["LELBOW"], 0] = 60.0 * np.arange(1, count)[:, None].ravel() / count
    a[1:, skeleton.index["RKNEE"], 0] = 30.0
    roots = skeleton.rest_root() + np.arange(count)[:, None] * [0.0, 0.0, 40.0]
    path = tmp_path / "keys.film"
    save_film(Film(skeleton, roots, a, np.ones(count, bool)), path)
    return path


def test_interpolate_writes_the_new_film(skeleton, tmp_path, capsys):
    src = _keys(skeleton, tmp_path)
    out = tmp_path / "out.film"
    assert main(["interpolate", str(src), "--inbetweens", "4", "-o", str(out)]) == 0
    film = load_film(out)
    assert len(film) == 3 + 2 * 4 and film.key_numbers == [1, 6, 11]
    np.testing.assert_allclose(np.diff(film.roots[:, 2]), 8.0)  # 40 cm over 5 steps (eq. 6)
    assert "11 frames, 3 key-frames" in capsys.readouterr().out


@pytest.mark.parametrize("mode", ["linear", "slerp", "spline"])
def test_modes_per_gap_counts_and_json_report(skeleton, tmp_path, capsys, mode):
    src = _keys(skeleton, tmp_path)
    out = tmp_path / "out.film"
    assert (
        main(
            [
                "interpolate",
                str(src),
                "-n",
                "2,5",
                "--mode",
                mode,
                "--ease",
                "0.3",
                "0.3",
                "--tension",
                "0.2",
                "-o",
                str(out),
                "--json",
            ]
        )
        == 0
    )
    report = json.loads(capsys.readouterr().out)
    assert report["frames"] == 3 + 2 + 5 and report["keys"] == [1, 4, 10] and report["mode"] == mode
    assert {"corrected", "planted", "foot_slide_cm", "unreachable_path_frames"} <= set(report)
    assert len(load_film(out)) == 10


def test_a_path_file_moves_the_ankle(skeleton, tmp_path, capsys):
    src = _keys(skeleton, tmp_path, 2)
    pf = tmp_path / "step.path"
    pf.write_text(
        "AOHM-PATH 1\npath LANKLE from 1 to 2\n  start tangent 0 10 40\n"
        "  point 9 14 20 tangent 0 0 40\n  end tangent 0 -10 40\n",
        encoding="utf-8",
    )
    out = tmp_path / "out.film"
    assert main(["interpolate", str(src), "-n", "9", "--path", str(pf), "-o", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    film = load_film(out)
    from aohm.kinematics.fk import forward

    ankle = forward(skeleton, film.roots, film.angles).positions[:, skeleton.index["LANKLE"]]
    if 6 not in report["unreachable_path_frames"]:
        np.testing.assert_allclose(ankle[5], [9, 14, 20], atol=1e-6)  # the middle control point


@pytest.mark.parametrize(
    "args, words",
    [
        (["-n", "-1"], "negative"),
        (["-n", "200000"], "allowed"),
        (["-n", "1,2,3"], "one per gap"),
        (["-n", "x"], "whole number"),
        (["-n", "3", "--mode", "cubic"], "invalid choice"),
        (["-n", "3", "--ease", "0.9", "0.9"], "ease"),
    ],
)
def test_bad_arguments_exit_2_and_touch_nothing(skeleton, tmp_path, capsys, args, words):
    src = _keys(skeleton, tmp_path)
    before = src.read_bytes()
    out = tmp_path / "out.film"
    assert _exit(["interpolate", str(src), *args, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err
    assert src.read_bytes() == before and not out.exists()


@pytest.mark.parametrize(
    "text, words",
    [
        ("AOHM-PATH 1\npath LTOE from 1\n start tangent 0 0 0\n end tangent 0 0 0\n", "unknown joint 'LTOE'"),
        ("AOHM-PATH 1\npath LANKLE from 1\n start tangent 0 zero 0\n end tangent 0 0 0\n", "expected a number"),
        ("AOHM-PATH 1\npath LANKLE from 2\n start tangent 0 0 0\n end tangent 0 0 0\n", "not a key-frame followed"),
    ],
)
def test_bad_path_files_exit_2(skeleton, tmp_path, capsys, text, words):
    src = _keys(skeleton, tmp_path, 2)
    pf = tmp_path / "bad.path"
    pf.write_text(text, encoding="utf-8")
    out = tmp_path / "out.film"
    assert main(["interpolate", str(src), "-n", "3", "--path", str(pf), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err and not out.exists()


def test_a_single_frame_is_refused(data_dir, tmp_path, capsys):
    out = tmp_path / "out.film"
    assert main(["interpolate", str(data_dir / "joint.file"), "-n", "3", "-o", str(out)]) == 2
    assert "at least two key-frames" in capsys.readouterr().err and not out.exists()


def _exit(argv):
    try:
        return main(argv)
    except SystemExit as e:  # argparse's own errors
        return e.code


def test_frames_outside_the_keys_are_kept_and_reported(skeleton, tmp_path, capsys):
    a = np.broadcast_to(skeleton.rest_state, (5, len(skeleton), 3)).copy()
    a[:, skeleton.index["LELBOW"], 0] = [10.0, 20.0, 30.0, 40.0, 50.0]
    src = tmp_path / "keys.film"
    save_film(
        Film(skeleton, np.broadcast_to(skeleton.rest_root(), (5, 3)), a, np.array([False, True, False, True, False])),
        src,
    )
    out = tmp_path / "out.film"
    assert main(["interpolate", str(src), "-n", "3", "-o", str(out)]) == 0
    film = load_film(out)
    assert len(film) == 1 + 5 + 1 and film.key_numbers == [2, 6]
    np.testing.assert_allclose(film.angles[[0, -1], skeleton.index["LELBOW"], 0], [10.0, 50.0])
    assert "frames 1, 7 lie before the first or after the last key-frame: kept unchanged" in capsys.readouterr().out


def test_the_root_lowered_for_the_legs_is_reported(skeleton, tmp_path, capsys):
    from tests.interp.test_legs import _stepping_film

    src = tmp_path / "step.film"
    save_film(_stepping_film(skeleton), src)
    before = src.read_bytes()
    out = tmp_path / "out.film"
    assert main(["interpolate", str(src), "-n", "9", "--mode", "spline", "--no-clamp", "-o", str(out), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["said"][0].startswith("both feet") and report["root_lowered_cm"][0] > 0
    assert report["lowered_frames"] and report["kept_frames"] == []
    assert main(["interpolate", str(src), "-n", "9", "--mode", "spline", "--no-clamp", "-o", str(out)]) == 0
    assert "body lowered up to" in capsys.readouterr().out
    assert (
        main(
            [
                "interpolate",
                str(src),
                "-n",
                "9",
                "--mode",
                "spline",
                "--no-clamp",
                "-o",
                str(out),
                "--json",
                "--keep-root-height",
            ]
        )
        == 0
    )
    report = json.loads(capsys.readouterr().out)
    assert report["root_lowered_cm"] == [0.0, 0.0, 0.0] and report["foot_slide_cm"][0] > 1.0
    assert src.read_bytes() == before
