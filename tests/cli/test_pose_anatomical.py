"""`aohm pose` shows each joint's anatomical values, and `--json` gives them as "anatomical"."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aohm import DATA_DIR
from aohm.cli import main
from aohm.io.film import save_film
from aohm.model.film import Film
from aohm.model.pose import Pose
from aohm.motion import apply_command
from aohm.motion.library import load_library


def _pose(capsys, *args):
    capsys.readouterr()
    code = main(["pose", *args])
    out = capsys.readouterr().out
    assert code == 0
    return out


def test_json_anatomical_is_zero_at_rest(capsys):
    rep = json.loads(_pose(capsys, str(DATA_DIR / "joint.file"), "--json"))
    assert len(rep["anatomical"]) == 18
    assert rep["anatomical"]["LHIP"] == {"flexion": 0.0, "abduction": 0.0, "rotation": 0.0}
    assert rep["anatomical"]["RKNEE"] == {"flexion": 0.0, "rotation": 0.0}
    assert all(v == 0.0 for axes in rep["anatomical"].values() for v in axes.values())


@pytest.fixture
def crouch_film(tmp_path, skeleton):
    lib, _ = load_library(user_path=False, skeleton=skeleton)
    pose = apply_command(skeleton, Pose.initial(skeleton), lib.get("CROUCH"), lib).pose
    path = tmp_path / "crouch.film"
    save_film(Film.single(skeleton, pose), path)
    return path


def test_a_crouch_reads_its_knees_bent_118_degrees(capsys, crouch_film):
    rep = json.loads(_pose(capsys, str(crouch_film), "--json"))
    for side in "LR":
        assert rep["anatomical"][f"{side}KNEE"]["flexion"] == pytest.approx(118, abs=1e-9)
        assert rep["anatomical"][f"{side}HIP"]["flexion"] == pytest.approx(100, abs=1e-9)
        assert rep["anatomical"][f"{side}ANKLE"]["flexion"] == pytest.approx(18, abs=1e-9)
    text = _pose(capsys, str(crouch_film))
    line = next(s for s in text.splitlines() if s.strip().startswith("LKNEE ") and "flexion" in s)
    assert "flexion   118.00" in line and "rotation     0.00" in line


def test_a_capture_has_no_anatomical_values(capsys):
    from tests.conftest import BVH_DIR

    rep = json.loads(_pose(capsys, str(BVH_DIR / "mocapbank_19joints.bvh"), "--json"))
    assert rep["anatomical"] == {} and rep["states"]
    assert np.isfinite(list(rep["positions"].values())).all()


def test_info_lists_the_anatomical_axes_of_each_joint(capsys):
    capsys.readouterr()
    assert main(["info", str(DATA_DIR / "joint.file"), "--json"]) == 0
    joints = {j["name"]: j for j in json.loads(capsys.readouterr().out)["joints"]}
    assert joints["LHIP"]["anatomical"] == ["flexion", "abduction", "rotation"]
    assert joints["RKNEE"]["anatomical"] == ["flexion", "rotation"]
    assert joints["LANKLE"]["anatomical"] == ["flexion", "rotation"]
    assert joints["UPPERTORSO"]["anatomical"] == ["flexion", "bending", "rotation"]
