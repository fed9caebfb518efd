"""CHANGE-PAR: changed values kept beside the originals (mod-val), reset gives them back."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model.pose import Pose
from aohm.motion.command import apply_command
from aohm.motion.library import load_library
from aohm.motion.command import MenuCommand
from aohm.motion.operations import ParameterError, Positioning, Rotation


@pytest.fixture
def library():
    lib, errors = load_library(user_path=False)
    assert errors == []
    return lib


def test_changed_parameters_give_the_changed_pose_and_reset_the_original(skeleton, library):
    cmd = library.get("STEP-RIGHT")
    p0 = Pose.initial(skeleton)
    original = apply_command(skeleton, p0, cmd, library).pose
    # the thesis's own example: the knee bends less (its -60 → -40; here flexion 60 → 40, θ the same)
    knee = next(
        i for i, op in enumerate(cmd.operations) if getattr(op, "joint", "") == "RKNEE" and op.axis == "flexion"
    )
    cmd.change_parameter(knee, [40.0])
    assert cmd.operations[knee].angle == 60.0 and cmd.changed[knee] == (40.0,)  # original kept
    changed = apply_command(skeleton, p0, cmd, library).pose
    assert changed.angles[skeleton.index["RKNEE"], 0] == pytest.approx(40.0, abs=1e-12)
    a0 = named_positions(skeleton, forward_pose(skeleton, original))["RANKLE"]
    a1 = named_positions(skeleton, forward_pose(skeleton, changed))["RANKLE"]
    # a straighter knee puts the ankle lower and further ahead: 43·(sin 70°) + 42·sin(70° − 40°)
    assert a1[2] - a0[2] == pytest.approx(42 * (np.sin(np.radians(30)) - np.sin(np.radians(10))), abs=1e-9)
    cmd.reset()
    assert not cmd.is_changed
    assert apply_command(skeleton, p0, cmd, library).pose == original


def test_change_parameter_checks_index_and_count(library):
    cmd = library.get("TURN-LEFT")
    with pytest.raises(ParameterError):
        cmd.change_parameter(5, [1.0])
    with pytest.raises(ParameterError):
        cmd.change_parameter(0, [1.0, 2.0])
    cmd.change_parameter(0, [45.0])
    cmd.reset(0)
    assert cmd.changed == {}


@pytest.mark.parametrize(
    "op",
    [
        Rotation("TAIL", 1, 10.0),
        Positioning("TAIL", 0.0, 5.0, 0.0, relative=True),
        Positioning("TAIL", 0.0, 100.0, 0.0),
    ],
)
def test_a_joint_the_figure_lacks_refuses_the_step_and_the_command_goes_on(skeleton, op):
    cmd = MenuCommand("OTHER-FIGURE", False, [op, Rotation("RKNEE", 1, 30.0)])
    result = apply_command(skeleton, Pose.initial(skeleton), cmd)
    assert len(result.refused) == 1 and "TAIL" in result.refused[0]
    assert (
        result.pose.angles[skeleton.index["RKNEE"], 0]
        == Pose.initial(skeleton).angles[skeleton.index["RKNEE"], 0] + 30.0
    )
