"""The command guides a newcomer: unknown subcommands, --list without a film, one wording for
a missing file, plurals and numbers rounded for people."""

import pytest

from aohm.cli import SUBCOMMANDS, main


def run_cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(
    "word, meant", [("rendr", "render"), ("intrpolate", "interpolate"), ("Info", "info"), ("aply", "apply")]
)
def test_a_misspelt_subcommand_is_named_with_the_command_meant(capsys, word, meant):
    code, out, err = run_cli(capsys, word, "films/wave.film")
    assert code == 2 and out == ""
    assert err.strip() == f"aohm: unknown command '{word}' (did you mean {meant}?)"


def test_a_word_like_no_command_lists_the_commands(capsys):
    code, _, err = run_cli(capsys, "xyzzy")
    assert code == 2 and err.startswith("aohm: unknown command 'xyzzy'")
    assert all(c in err for c in SUBCOMMANDS) and len(err.strip().splitlines()) == 1


def test_an_existing_file_named_like_a_command_still_opens_as_a_film(tmp_path, monkeypatch, capsys):
    # 'aohm rendr' with a file called rendr here means that file, not a misspelt command
    monkeypatch.chdir(tmp_path)
    (tmp_path / "rendr").write_text("not a film\n")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.delenv("QT_QPA_PLATFORM", raising=False)
    code, _, err = run_cli(capsys, "rendr")
    assert code == 2 and "unknown command" not in err and "no display" in err


def test_apply_list_needs_no_film(capsys):
    code, out, err = run_cli(capsys, "apply", "--list")
    assert code == 0 and "STEP-RIGHT" in out and "system" in out


def test_apply_without_a_film_applies_to_the_default_figure(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # an empty folder: nothing to find but the package
    code, out, err = run_cli(capsys, "apply", "--command", "STEP-RIGHT", "--append", "-o", "x.film")
    assert code == 0 and out.startswith("x.film: STEP-RIGHT applied, added as frame 2"), err


def test_info_alone_describes_the_default_figure(capsys):
    from aohm import DATA_DIR

    code, out, _ = run_cli(capsys, "info")
    assert code == 0 and out.splitlines()[0].startswith(f"{DATA_DIR / 'joint.file'}: skeleton, 18 joints")


@pytest.mark.parametrize(
    "args",
    [
        ["info", "{m}"],
        ["pose", "{m}"],
        ["gui", "{m}"],
        ["render", "{m}", "-o", "x.png"],
        ["apply", "{m}", "-c", "STEP-RIGHT", "-o", "x.film"],
        ["apply", "--commands", "{m}", "--list"],
        ["convert", "{m}", "x.bvh"],
        ["interpolate", "{m}", "-o", "x.film"],
        ["walk", "--from", "{m}", "-o", "x.film"],
        ["walk", "--figure", "{m}", "-o", "x.film"],
        ["position", "{m}", "--joint", "RWRIST", "--goal", "0", "0", "0"],
    ],
)
def test_one_wording_for_a_missing_file_everywhere(tmp_path, capsys, args):
    missing = str(tmp_path / "missing.film")
    code, out, err = run_cli(capsys, *[a.format(m=missing) for a in args])
    assert code == 2 and err == f"aohm: {missing}: no such file\n"
    assert not (tmp_path / "x.film").exists()


def test_a_missing_path_file_is_worded_the_same(tmp_path, capsys):
    from aohm import FILMS_DIR

    missing = tmp_path / "none.path"
    code, _, err = run_cli(
        capsys, "interpolate", str(FILMS_DIR / "wave.film"), "--path", str(missing), "-o", str(tmp_path / "x.film")
    )
    assert code == 2 and err == f"aohm: {missing}: no such file\n"


def test_one_of_a_thing_is_singular(tmp_path, capsys):
    out_film = tmp_path / "one.film"
    code, out, _ = run_cli(capsys, "walk", "--steps", "1", "-o", str(out_film))
    assert code == 0 and "1 step of" in out and "1 steps" not in out
    from aohm import DATA_DIR

    code, out, _ = run_cli(capsys, "info", str(DATA_DIR / "joint.file"))
    assert "1 frame at" in out and "key-frame 1" in out and "frame(s)" not in out
    code, out, _ = run_cli(capsys, "convert", str(DATA_DIR / "joint.file"), str(tmp_path / "fig.film"))
    assert code == 0 and "1 frame at" in out and "1 frames" not in out


def test_people_read_rounded_numbers_and_json_keeps_full_precision():
    from aohm.cli.output import NOISE, number, plural

    assert number(1.6e-14) == "0" and number(-3e-7) == "0" and number(0.0) == "0"
    assert number(105.6123) == "106" and number(105.6123, 4) == "105.6"
    assert number(1.23456e-5) == "0.0000123"  # small but real: no exponent
    assert "e" not in number(5.123456e6, 4) and float(number(5.123456e6, 4)) == 5.123e6
    assert number(float("nan")) == "n/a"
    assert number(NOISE * 2) != "0"
    assert (
        plural(1, "frame") == "1 frame"
        and plural(0, "frame") == "0 frames"
        and plural(3, "key-frame") == "3 key-frames"
    )


def test_a_reached_goal_prints_0_cm_and_json_keeps_every_digit(capsys):
    import json

    args = ["position", "--joint", "RWRIST", "--goal", "-40", "185", "10"]
    code, out, _ = run_cli(capsys, *args)
    assert code == 0 and "e-" not in out
    code, js, _ = run_cli(capsys, *args, "--json")
    rep = json.loads(js)
    assert rep["distance"] < 1e-6 and ", 0 cm from the goal" in out
    # the JSON numbers are the solver's floats, not rounded copies
    from aohm.io.figure import default_skeleton
    from aohm.kinematics.positioning import position_joint
    from aohm.model.pose import Pose
    import numpy as np

    sk = default_skeleton()
    result = position_joint(sk, Pose.initial(sk), "RWRIST", np.array([-40.0, 185.0, 10.0]))
    assert rep["achieved"] == [float(v) for v in result.achieved]
    assert rep["changed"]["RSHOULDER"] == [float(v) for v in result.changed["RSHOULDER"]]


def test_demo_films_open_by_name_and_unknown_names_list_the_demos(capsys, monkeypatch):
    from aohm import FILMS_DIR, demo_film, demo_names

    assert demo_film("wave") == FILMS_DIR / "wave.film" and demo_film("wave.film") == FILMS_DIR / "wave.film"
    assert "wave" in demo_names() and "walk" in demo_names()
    monkeypatch.setenv("DISPLAY", ":0")
    code, _, err = run_cli(capsys, "gui", "--demo", "nope")
    assert code == 2 and "no demo film called 'nope'" in err and "wave" in err
    code, _, err = run_cli(capsys, "gui", "x.film", "--demo", "wave")
    assert code == 2 and "not both" in err


def test_an_option_only_the_editor_has_starts_the_editor(capsys, monkeypatch):
    monkeypatch.setenv("DISPLAY", ":0")
    code, _, err = run_cli(capsys, "--demo", "nope")  # reaches gui: the demo name is checked there
    assert code == 2 and "no demo film called 'nope'" in err
