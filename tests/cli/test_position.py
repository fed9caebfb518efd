"""``aohm position``: JSON shape, exit codes, and -o writing the changed frame only."""

import json

import numpy as np
import pytest

from aohm import DATA_DIR
from aohm.cli import main
from aohm.io.film import load_film
from aohm.io.figure import default_skeleton
from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model.film import Film
from aohm.model.pose import Pose, limit_mask


def run_cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def shoulder():
    sk = default_skeleton()
    return named_positions(sk, forward_pose(sk, Pose.initial(sk)))["RSHOULDER"]


def test_json_report_for_a_reached_wrist(capsys):
    goal = shoulder() + [-5, -20, 30]
    code, out, _ = run_cli(capsys, "position", "--joint", "RWRIST", "--goal", *map(str, goal), "--json")
    rep = json.loads(out)
    assert code == 0
    assert rep["status"] == "reached" and rep["reason"] is None
    assert set(rep["changed"]) == {"RSHOULDER", "RELBOW"} and all(len(v) == 3 for v in rep["changed"].values())
    assert np.allclose(rep["achieved"], goal, atol=1e-5) and rep["distance"] < 1e-6
    assert rep["method"] == "reach" and rep["swivel_intervals"]


def test_unreachable_exits_3_with_the_reason(capsys):
    goal = shoulder() + [0, 0, 80]
    code, out, _ = run_cli(capsys, "position", "--joint", "RWRIST", "--goal", *map(str, goal), "--json")
    rep = json.loads(out)
    assert code == 3
    assert rep["status"] == "unreachable" and rep["reason"].startswith("too far by 23 cm")
    assert rep["changed"] == {} and rep["distance"] > 23
    code, out, err = run_cli(capsys, "position", "--joint", "RWRIST", "--goal", *map(str, goal))
    assert code == 3 and "unreachable: too far by 23 cm" in err and "unreachable" not in out


@pytest.mark.parametrize("goal", [["-1e308", "0", "0"], ["0", "-.5e3", "0"], ["-1E+20", "0", "0"]])
def test_negative_exponent_numbers_are_values_not_options(capsys, goal):
    """'-1e308' is a number; beyond ±1e12 cm the goal is refused (exit 2)."""
    code, out, err = run_cli(capsys, "position", "--joint", "RWRIST", "--goal", *goal)
    assert "expected 3 argument" not in err and "unrecognized" not in err
    far = abs(float(min(goal, key=lambda w: float(w)))) > 1e12
    assert code == (2 if far else 3) and ("beyond" in err) == far


@pytest.mark.parametrize(
    "args,message",
    [
        (["--joint", "RWIRST", "--goal", "0", "100", "0"], "unknown joint 'RWIRST'"),
        (["--joint", "RWRIST", "--goal", "nan", "100", "0"], "not a finite point"),
        (["--joint", "RWRIST", "--goal", "inf", "100", "0"], "not a finite point"),
        (["--joint", "RWRIST", "--goal", "0", "100", "0", "--keep", "LFOOT"], "unknown joint 'LFOOT'"),
    ],
)
def test_bad_input_exits_2_with_a_message(capsys, args, message):
    code, out, err = run_cli(capsys, "position", *args)
    assert code == 2 and message in err and "Traceback" not in err


def test_bad_swivel_and_frame_exit_2(capsys):
    with pytest.raises(SystemExit) as e:
        main(["position", "--joint", "RWRIST", "--goal", "0", "100", "0", "--swivel", "sideways"])
    assert e.value.code == 2
    code, _, err = run_cli(
        capsys, "position", str(DATA_DIR / "joint.file"), "--frame", "4", "--joint", "RWRIST", "--goal", "0", "100", "0"
    )
    assert code == 2 and "frame 4" in err


def test_output_film_gets_the_changed_frame_and_the_input_is_untouched(capsys, tmp_path):
    sk = default_skeleton()
    pose = Pose.initial(sk)
    film = Film(sk, np.stack([pose.root] * 2), np.stack([pose.angles] * 2), np.array([True, False]))
    src = tmp_path / "in.film"
    from aohm.io.film import save_film

    save_film(film, src)
    before = src.read_text()
    out = tmp_path / "out.film"
    goal = named_positions(sk, forward_pose(sk, pose))["LSHOULDER"] + [5, -20, 30]
    code, text, _ = run_cli(
        capsys,
        "position",
        str(src),
        "--frame",
        "2",
        "--joint",
        "LWRIST",
        "--goal",
        *map(str, goal),
        "--swivel",
        "largest",
        "-o",
        str(out),
    )
    assert code == 0 and "reached" in text
    assert src.read_text() == before
    got = load_film(out)
    # the positioned frame is a key now: an inbetween would follow its keys, not the goal
    assert len(got) == 2 and list(got.keys) == [True, True]
    assert np.array_equal(got.angles[0], pose.angles)
    p2 = got.load_frame(2)
    assert np.linalg.norm(named_positions(sk, forward_pose(sk, p2))["LWRIST"] - goal) < 1e-5
    assert limit_mask(sk, got.angles).all()
    # unreachable: nothing is written
    far = tmp_path / "far.film"
    code, _, _ = run_cli(capsys, "position", str(src), "--joint", "LWRIST", "--goal", "0", "300", "0", "-o", str(far))
    assert code == 3 and not far.exists()


def test_keep_and_pole_options(capsys):
    sk = default_skeleton()
    pos = named_positions(sk, forward_pose(sk, Pose.initial(sk)))
    goal = pos["RSHOULDER"] + [0, 0, 62]  # beyond the arm: the body leans, the feet stay
    code, out, _ = run_cli(
        capsys, "position", "--joint", "RWRIST", "--goal", *map(str, goal), "--keep", "LANKLE", "RANKLE", "--json"
    )
    rep = json.loads(out)
    assert code == 0 and rep["method"] == "dls" and rep["distance"] < 1e-5
    assert "LHIP" in rep["changed"] and rep["root"] != [0.0, 100.0, 0.0]
    goal = pos["RSHOULDER"] + [-5, -20, 30]
    code, out, _ = run_cli(
        capsys, "position", "--joint", "RWRIST", "--goal", *map(str, goal), "--pole", "-60", "100", "-40", "--json"
    )
    assert code == 0 and json.loads(out)["status"] == "reached"
