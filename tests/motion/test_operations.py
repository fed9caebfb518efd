"""Primitive operations R / T / P / call: relative vs absolute, refusals, order (thesis 3.2.1)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model.pose import Pose, limit_mask
from aohm.motion.command import MenuCommand, apply_command, apply_operation, rotated_state
from aohm.motion.frames import local_rotation
from aohm.motion.library import Library
from aohm.motion.operations import Call, ParameterError, Positioning, Rotation, Translation


def test_relative_rotation_adds_and_absolute_sets(skeleton):
    p = Pose.initial(skeleton)
    j = skeleton.index["RKNEE"]
    once = apply_operation(skeleton, p, Rotation("RKNEE", 1, 30.0, relative=True)).pose
    twice = apply_operation(skeleton, once, Rotation("RKNEE", 1, 30.0, relative=True)).pose
    assert once.angles[j, 0] == 30.0 and twice.angles[j, 0] == 60.0
    set_twice = apply_operation(skeleton, once, Rotation("RKNEE", 1, 30.0, relative=False)).pose
    assert set_twice.angles[j, 0] == 30.0
    assert p == Pose.initial(skeleton)  # the input pose is untouched


def test_refused_rotation_names_the_limit_and_the_rest_still_runs(skeleton):
    cmd = MenuCommand(
        "TEST",
        False,
        [
            Rotation("RKNEE", 1, 200.0, relative=False),  # knee limit 140
            Rotation("LKNEE", 1, 30.0),
        ],
    )
    r = apply_command(skeleton, Pose.initial(skeleton), cmd)
    assert len(r.refused) == 1
    msg = r.refused[0]
    assert "RKNEE" in msg and "θ" in msg and "200" in msg and "140" in msg and "not allowed" in msg
    assert r.pose.angles[skeleton.index["RKNEE"], 0] == 0.0
    assert r.pose.angles[skeleton.index["LKNEE"], 0] == 30.0


def test_rotation_of_a_missing_degree_of_freedom_is_refused(skeleton):
    r = apply_operation(skeleton, Pose.initial(skeleton), Rotation("RKNEE", 2, 10.0))  # a knee has no φ
    assert r.refused and "RKNEE" in r.refused[0] and "φ" in r.refused[0]
    assert r.pose == Pose.initial(skeleton)


def test_translation_relative_and_absolute(skeleton):
    p = Pose.initial(skeleton)
    moved = apply_operation(skeleton, p, Translation(1.0, -2.0, 3.0)).pose
    assert np.array_equal(moved.root, p.root + [1, -2, 3])
    put = apply_operation(skeleton, moved, Translation(5.0, 90.0, 7.0, relative=False)).pose
    assert np.array_equal(put.root, [5, 90, 7])


def test_order_matters_positioning_after_translation_differs(skeleton):
    goal = Positioning("RWRIST", -18.0, 110.0, 40.0, relative=False)
    move = Translation(0.0, 0.0, 20.0)
    a = apply_command(skeleton, Pose.initial(skeleton), MenuCommand("A", False, [move, goal]))
    b = apply_command(skeleton, Pose.initial(skeleton), MenuCommand("B", False, [goal, move]))
    assert not a.refused and not b.refused
    wa = named_positions(skeleton, forward_pose(skeleton, a.pose))["RWRIST"]
    wb = named_positions(skeleton, forward_pose(skeleton, b.pose))["RWRIST"]
    assert np.allclose(wa, [-18, 110, 40], atol=1e-3)  # reached after the move
    assert np.allclose(wb, [-18, 110, 60], atol=1e-3)  # reached, then carried along
    assert not np.allclose(a.pose.angles, b.pose.angles)


def test_relative_positioning_is_from_where_the_joint_is(skeleton):
    p = Pose.initial(skeleton)
    before = named_positions(skeleton, forward_pose(skeleton, p))["LWRIST"]
    r = apply_operation(skeleton, p, Positioning("LWRIST", 0.0, 20.0, 30.0, relative=True))
    assert not r.refused
    after = named_positions(skeleton, forward_pose(skeleton, r.pose))["LWRIST"]
    assert np.allclose(after, before + [0, 20, 30], atol=1e-3)
    assert limit_mask(skeleton, r.pose.angles).all()


def test_unreachable_positioning_is_refused_and_pose_kept(skeleton):
    r = apply_operation(skeleton, Pose.initial(skeleton), Positioning("RWRIST", -18.0, 143.0, 200.0))
    assert r.refused and "RWRIST" in r.refused[0]
    assert r.pose == Pose.initial(skeleton)


def test_call_runs_the_other_command_with_its_changed_values(skeleton):
    inner = MenuCommand("BEND", True, [Rotation("RELBOW", 1, 40.0, relative=False)])
    outer = MenuCommand("OUTER", False, [Call("BEND"), Rotation("LELBOW", 1, 10.0)])
    lib = Library([inner, outer], user_path="/nonexistent/x")
    r = apply_command(skeleton, Pose.initial(skeleton), outer, lib)
    assert r.pose.angles[skeleton.index["RELBOW"], 0] == 40.0
    inner.change_parameter(0, [70.0])
    r = apply_command(skeleton, Pose.initial(skeleton), outer, lib)
    assert r.pose.angles[skeleton.index["RELBOW"], 0] == 70.0


def test_a_call_of_itself_at_run_time_is_refused_not_looping(skeleton):
    loop = MenuCommand("LOOP", False, [Rotation("LELBOW", 1, 1.0), Call("LOOP")])
    lib = Library([loop], user_path="/nonexistent/x")
    r = apply_command(skeleton, Pose.initial(skeleton), loop, lib)
    assert r.refused and "calls itself" in r.refused[0]
    assert r.pose.angles[skeleton.index["LELBOW"], 0] == 1.0


def test_operation_parameters_are_validated():
    with pytest.raises(ParameterError):
        Rotation("RKNEE", 4, 1.0)
    with pytest.raises(ParameterError):
        Translation(0, 0, 0).with_parameters([1, 2])
    with pytest.raises(ParameterError):
        Rotation("RKNEE", 1, 0).with_parameters([float("nan")])


@settings(max_examples=60, deadline=None)
@given(
    theta=st.floats(-170, 170),
    phi=st.floats(-180, 180),
    psi=st.floats(-60, 60),
    joint=st.sampled_from(["LSHOULDER", "RHIP", "UPPERTORSO", "LWRIST"]),
)
def test_a_relative_theta_step_is_kept_as_written_and_undone_by_its_opposite(skeleton, theta, phi, psi, joint):
    """θ by +x then θ by −x comes back to the start, whatever the sign θ passes through (the
    editor's slider keeps a negative θ as it is, and DEFINE-COM records its steps as changes);
    the state it gives is the same joint rotation as the number written: S(θ, φ, ψ)."""
    j = skeleton.index[joint]
    start = np.array([0.0, phi, psi if skeleton.free[j, 2] else 0.0])
    new = rotated_state(skeleton, j, start, Rotation(joint, 1, theta, relative=True))
    assert new[0] == pytest.approx(theta) and -180 <= new[1] <= 180
    raw = start.copy()
    raw[0] = theta
    assert np.allclose(local_rotation(skeleton, j, new), local_rotation(skeleton, j, raw), atol=1e-9)
    back = rotated_state(skeleton, j, new, Rotation(joint, 1, -theta, relative=True))
    assert np.allclose(local_rotation(skeleton, j, back), local_rotation(skeleton, j, start), atol=1e-9)
