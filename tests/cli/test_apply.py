"""``aohm apply FILM --command NAME [--frame N | --append] -o OUT``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from aohm import DATA_DIR
from aohm.cli import main
from aohm.io.figure import default_skeleton
from aohm.io.film import load_film, save_film
from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model.film import Film

JOINT_FILE = str(DATA_DIR / "joint.file")


@pytest.fixture(autouse=True)
def no_user_file(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))


def test_apply_step_right_to_the_figure_file(tmp_path, capsys):
    out = tmp_path / "step.film"
    assert main(["apply", JOINT_FILE, "--command", "STEP-RIGHT", "-o", str(out), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["command"] == "STEP-RIGHT" and rep["frame"] == 1 and rep["refused"] == []
    film = load_film(out)
    p = named_positions(film.skeleton, forward_pose(film.skeleton, film.load_frame(1)))
    assert p["RANKLE"][2] - p["LANKLE"][2] >= 20 and p["LWRIST"][2] > p["RWRIST"][2]
    assert set(rep["changed"]) >= {"RHIP", "RKNEE", "UPPERTORSO", "LSHOULDER", "RSHOULDER", "LELBOW", "RELBOW"}


def test_append_adds_a_key_after_the_last_frame_and_frame_replaces(tmp_path):
    sk = default_skeleton()
    src = tmp_path / "two.film"
    save_film(Film(sk, np.tile(sk.rest_root(), (2, 1)), np.tile(sk.rest_state, (2, 1, 1)), [True, False]), src)
    out = tmp_path / "out.film"
    assert main(["apply", str(src), "--command", "turn-left", "--append", "-o", str(out)]) == 0
    film = load_film(out)
    assert len(film) == 3 and film.is_key(3) and film.load_frame(3).angles[0, 2] == 90
    assert main(["apply", str(out), "--command", "BOW", "--frame", "2", "-o", str(out)]) == 0
    film = load_film(out)
    assert len(film) == 3 and film.is_key(2) and film.load_frame(2).angles[1, 0] == 45


def test_unknown_command_and_bad_frame_exit_2_and_write_nothing(tmp_path, capsys):
    out = tmp_path / "never.film"
    assert main(["apply", JOINT_FILE, "--command", "MOONWALK", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "MOONWALK" in err and "Traceback" not in err
    assert main(["apply", JOINT_FILE, "--command", "SIT", "--frame", "7", "-o", str(out)]) == 2
    assert "frame 7" in capsys.readouterr().err
    assert not out.exists()


def test_refused_steps_are_reported_and_the_rest_applied(tmp_path, capsys):
    cmds = tmp_path / "m-com.file"
    cmds.write_text(
        "AOHM-MENU-COMMANDS 1\ncommand TOO-FAR\n    rotate RKNEE theta to 170\n    rotate LKNEE theta to 30\nend\n"
    )
    out = tmp_path / "o.film"
    assert main(["apply", JOINT_FILE, "--commands", str(cmds), "-c", "TOO-FAR", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "refused" in err and "RKNEE" in err and "not allowed" in err
    pose = load_film(out).load_frame(1)
    assert pose.angles[13, 0] == 30 or pose.state(default_skeleton(), "LKNEE")[0] == 30
    assert pose.state(default_skeleton(), "RKNEE")[0] == 0


def test_broken_commands_are_warned_about_and_the_rest_works(tmp_path, capsys):
    cmds = tmp_path / "m-com.file"
    cmds.write_text(
        "AOHM-MENU-COMMANDS 1\ncommand BAD\n    rotate NOSE theta to 1\nend\n"
        "command GOOD\n    rotate NECK theta to 10\nend\n"
    )
    out = tmp_path / "o.film"
    assert main(["apply", JOINT_FILE, "--commands", str(cmds), "-c", "GOOD", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"{cmds}:3" in err and "NOSE" in err
    assert main(["apply", JOINT_FILE, "--commands", str(cmds), "-c", "BAD", "-o", str(out)]) == 2


def test_list_shows_system_and_user_commands(tmp_path, capsys):
    user = tmp_path / "u.file"
    user.write_text("AOHM-MENU-COMMANDS 1\ncommand MINE\n    call BOW\nend\n")
    assert main(["apply", JOINT_FILE, "--list", "--json", "--user-commands", str(user)]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)["commands"]}
    assert rows["STEP-RIGHT"]["system"] and not rows["MINE"]["system"] and len(rows) >= 16


def test_missing_output_is_a_message_not_a_traceback(capsys):
    assert main(["apply", JOINT_FILE, "--command", "SIT"]) == 2
    assert "-o" in capsys.readouterr().err


def test_a_missing_user_commands_file_is_reported(tmp_path, capsys):
    from aohm import DATA_DIR

    out = tmp_path / "o.film"
    assert (
        main(
            [
                "apply",
                str(DATA_DIR / "joint.file"),
                "--command",
                "SIT",
                "--user-commands",
                str(tmp_path / "nope.file"),
                "-o",
                str(out),
            ]
        )
        == 0
    )
    err = capsys.readouterr().err
    assert "nope.file: no such file" in err and "skipped" not in err


def test_a_capture_hears_once_that_the_default_figure_s_commands_do_not_apply(capsys):
    capture = Path(__file__).parents[1] / "io" / "data" / "bvh" / "hips_below_still_root.bvh"
    assert main(["apply", str(capture), "--list"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert "16 commands skipped: they name joints this figure does not have (" in err[0] and "WAIST" in err[0]
    assert main(["apply", str(capture), "--list", "--json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["errors"]) == 16  # the JSON keeps each one


def test_a_few_commands_with_unknown_joints_are_named_with_their_lines(tmp_path, capsys):
    from aohm.motion.library import SUMMED_FROM

    cmds = tmp_path / "m-com.file"
    blocks = "".join(f"command BAD{k}\n    rotate NOSE{k} theta to 1\nend\n" for k in range(SUMMED_FROM))
    cmds.write_text("AOHM-MENU-COMMANDS 1\n" + blocks)
    assert main(["apply", JOINT_FILE, "--commands", str(cmds), "--list"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"{SUMMED_FROM} commands skipped" in err[0] and "NOSE0, NOSE1" in err[0]
    cmds.write_text(
        "AOHM-MENU-COMMANDS 1\n"
        + "".join(f"command BAD{k}\n    rotate NOSE{k} theta to 1\nend\n" for k in range(SUMMED_FROM - 1))
    )
    assert main(["apply", JOINT_FILE, "--commands", str(cmds), "--list"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == SUMMED_FROM - 1 and f"{cmds}:3" in err[0] and err[0].endswith("(command skipped)")


def test_a_command_skipped_for_an_unknown_joint_is_named_as_skipped_not_unknown(tmp_path, capsys):
    cmds = tmp_path / "raise.file"
    cmds.write_text("AOHM-MENU-COMMANDS 1\ncommand RAISE-RIGHT-ARM\n    rotate RightArm theta by 50\nend\n")
    out = tmp_path / "o.film"
    assert main(["apply", JOINT_FILE, "--commands", str(cmds), "-c", "raise-right-arm", "-o", str(out)]) == 2
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert last == (
        f"aohm: menu command 'RAISE-RIGHT-ARM' was skipped: {cmds}:3: it names the joint 'RightArm', "
        "which this figure does not have"
    )
    assert not out.exists()
    assert main(["apply", JOINT_FILE, "--commands", str(cmds), "-c", "NOPE", "-o", str(out)]) == 2
    assert "unknown menu command 'NOPE'" in capsys.readouterr().err  # a name no file defines
