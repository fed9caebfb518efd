"""Anatomical values (aohm.model.anatomy) against an independent computation: each joint's
rotation built by hand from elementary rotations about the world axes, as docs/design.md
states the convention, compared with the figure's forward kinematics; both ways."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model import anatomy
from aohm.model.pose import Pose, joint_limit_mask
from aohm.motion import apply_command
from aohm.motion.library import load_library


def rx(a):
    c, s = np.cos(np.radians(a)), np.sin(np.radians(a))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = np.cos(np.radians(a)), np.sin(np.radians(a))
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    c, s = np.cos(np.radians(a)), np.sin(np.radians(a))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


ELEMENTARY = {"x": rx, "y": ry, "z": rz}

# The convention as docs/design.md writes it: (kind, [(world axis, sign) per anatomical axis in
# order]); a positive value is flexion, abduction, internal rotation (trunk: forward, right, left)
SPINE = [("x", 1), ("z", 1), ("y", 1)]
TABLE = {
    "WAIST": ("cardan", SPINE),
    "UPPERTORSO": ("cardan", SPINE),
    "NECK": ("cardan", [SPINE[0], SPINE[2]]),
    "THROAT": ("direction", SPINE[:2]),
}
for side, p in ((1, "L"), (-1, "R")):
    TABLE[p + "HIP"] = ("cardan", [("x", -1), ("z", side), ("y", -side)])
    TABLE[p + "KNEE"] = ("cardan", [("x", 1), ("y", -side)])
    TABLE[p + "ELBOW"] = ("cardan", [("x", -1), ("y", -side)])
    TABLE[p + "SHOULDER"] = ("swing", [("x", -1), ("z", side), ("y", -side)])
    TABLE[p + "ANKLE"] = ("direction", [("x", -1), ("y", -side)])
    TABLE[p + "WRIST"] = ("direction", [("z", -side), ("x", -1)])
    TABLE[p + "CLAVICLE"] = ("direction", [("y", -side), ("z", side)])

UNIT = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]), "z": np.array([0, 0, 1.0])}


def by_hand(joint: str, values) -> np.ndarray:
    """The joint's rotation relative to its parent from its anatomical values, by hand."""
    kind, axes = TABLE[joint]
    if kind == "swing":
        (fa, fs), (aa, as_), (ra, rs) = axes
        w = np.radians(values[0]) * fs * UNIT[fa] + np.radians(values[1]) * as_ * UNIT[aa]
        angle = np.linalg.norm(w)
        k = np.zeros((3, 3)) if angle == 0 else np.cross(np.eye(3), w / angle)  # [u]x: row i is e_i × u
        swing = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)
        return swing @ ELEMENTARY[ra](rs * values[2])
    r = np.eye(3)
    for (a, s), v in zip(axes, values):
        r = r @ ELEMENTARY[a](s * v)
    return r


def test_the_swing_by_hand_is_a_rotation_about_its_axis():
    # the hand-made swing (Rodrigues) turns a pure flexion exactly as Rx does
    assert np.allclose(by_hand("LSHOULDER", [30, 0, 0]), rx(-30))
    assert np.allclose(by_hand("LSHOULDER", [0, 90, 0]) @ [0, -1, 0], [1, 0, 0])  # left arm out to +X


JOINTS = sorted(TABLE)


def _segment(skeleton, joint, posed):
    """The world direction of the joint's segment from the figure's joint positions."""
    j = skeleton.index[joint]
    where = named_positions(skeleton, posed)
    end = where[f"{joint}.end"] if f"{joint}.end" in where else posed.positions[skeleton.axis_child[j]]
    d = end - posed.positions[j]
    return d / np.linalg.norm(d)


def _rest_segment(skeleton, joint):
    return _segment(skeleton, joint, forward_pose(skeleton, Pose.initial(skeleton)))


def _bent_pose(skeleton, seed):
    """A pose with the ancestors turned too, so the parent frame is not the world's."""
    rng = np.random.default_rng(seed)
    pose = Pose.initial(skeleton)
    pose.angles = pose.angles + rng.uniform(-20, 20, pose.angles.shape) * skeleton.free
    return pose


def _local(skeleton, joint, posed):
    j = skeleton.index[joint]
    parent = skeleton.parents[j]
    world = posed.rotations[j]
    return world if parent < 0 else posed.rotations[parent].T @ world


def test_every_joint_of_the_default_figure_reads_in_anatomical_terms(skeleton):
    read = anatomy.pose_anatomical(skeleton, Pose.initial(skeleton).angles)
    assert set(read) == set(skeleton.names) == set(TABLE)


def test_the_rest_pose_reads_zero_on_every_axis(skeleton):
    read = anatomy.pose_anatomical(skeleton, Pose.initial(skeleton).angles)
    for joint, values in read.items():
        assert values and all(abs(v) < 1e-9 for v in values.values()), joint
    # and zero on every axis is the rest state to the last bit
    for j in range(len(skeleton)):
        zero = np.zeros(len(anatomy.convention(skeleton, j).words))
        assert np.array_equal(anatomy.states_from_anatomical(skeleton, j, zero), skeleton.rest_state[j])


angle = st.floats(-175, 175)
middle = st.floats(-80, 80)


@settings(deadline=None)  # timing is not what this tests (a loaded machine ran one example 270 ms)
@given(joint=st.sampled_from(JOINTS), a=angle, b=middle, c=angle, seed=st.integers(0, 1000))
def test_anatomical_to_states_gives_the_hand_built_rotation(skeleton, joint, a, b, c, seed):
    """anatomical → (θ, φ, ψ) → forward kinematics equals the hand-built rotation (or, for a
    joint without twist, the hand-built direction of its segment)."""
    kind, axes = TABLE[joint]
    j = skeleton.index[joint]
    if kind == "swing":
        assume(np.hypot(a, b) < 175)  # away from the arm straight overhead
        values = [a, b, c]
    elif len(axes) == 2:
        values = [a, b]
    else:
        values = [a, b, c]
    pose = _bent_pose(skeleton, seed)
    pose.angles[j] = anatomy.states_from_anatomical(skeleton, j, values)
    posed = forward_pose(skeleton, pose)
    if kind == "direction":
        parent = posed.rotations[skeleton.parents[j]]
        want = parent @ by_hand(joint, values) @ _rest_segment(skeleton, joint)
        assert np.allclose(_segment(skeleton, joint, posed), want, atol=1e-9)
    else:
        assert np.allclose(_local(skeleton, joint, posed), by_hand(joint, values), atol=1e-9)
    # and back: the values read are the values given
    back = anatomy.anatomical(skeleton, j, pose.angles[j])
    assert np.allclose(anatomy.wrap_degrees(back - values), 0, atol=1e-7)


@settings(deadline=None)
@given(
    joint=st.sampled_from(JOINTS),
    t=st.floats(0, 170),
    p=st.floats(-180, 180),
    s=st.floats(-180, 180),
    seed=st.integers(0, 1000),
)
def test_states_to_anatomical_rebuild_the_figure_rotation(skeleton, joint, t, p, s, seed):
    """(θ, φ, ψ) → anatomical → the hand-built rotation equals the figure's own forward
    kinematics of those (θ, φ, ψ), and converting back gives the same rotation."""
    kind, _ = TABLE[joint]
    j = skeleton.index[joint]
    state = np.where(skeleton.free[j], [t, p, s], skeleton.rest_state[j])
    pose = _bent_pose(skeleton, seed)
    pose.angles[j] = state
    posed = forward_pose(skeleton, pose)
    if kind == "direction":
        # a direction the two angles can name (the ankle's foot cannot point straight sideways)
        d = posed.rotations[skeleton.parents[j]].T @ _segment(skeleton, joint, posed)
        e1 = UNIT[TABLE[joint][1][0][0]]
        r0 = _rest_segment(skeleton, joint)
        assume(abs(d @ e1) < 0.98 * np.sqrt(1 - (r0 @ UNIT[TABLE[joint][1][1][0]]) ** 2))
    values = anatomy.anatomical(skeleton, j, state)
    if kind == "direction":
        parent = posed.rotations[skeleton.parents[j]]
        want = parent @ by_hand(joint, values) @ _rest_segment(skeleton, joint)
        assert np.allclose(_segment(skeleton, joint, posed), want, atol=1e-9)
    else:
        if kind == "swing":
            assume(np.hypot(values[0], values[1]) < 175)
        assert np.allclose(_local(skeleton, joint, posed), by_hand(joint, values), atol=1e-9)
    again = pose.copy()
    again.angles[j] = anatomy.states_from_anatomical(skeleton, j, values)
    again_posed = forward_pose(skeleton, again)
    assert np.allclose(
        again_posed.rotations[j] if kind != "direction" else _segment(skeleton, joint, again_posed),
        posed.rotations[j] if kind != "direction" else _segment(skeleton, joint, posed),
        atol=1e-9,
    )


def test_a_hinge_reads_its_bend_as_flexion_and_its_twist_as_rotation(skeleton):
    j = skeleton.index["LKNEE"]
    assert anatomy.convention(skeleton, j).words == ("flexion", "rotation")
    assert np.allclose(anatomy.anatomical(skeleton, j, [50, 0, 10]), [50, 10])
    j = skeleton.index["RKNEE"]
    assert np.allclose(anatomy.anatomical(skeleton, j, [50, 0, 10]), [50, -10])  # mirrored


@pytest.fixture(scope="module")
def crouch(skeleton):
    lib, errors = load_library(user_path=False, skeleton=skeleton)
    assert not errors
    result = apply_command(skeleton, Pose.initial(skeleton), lib.get("CROUCH"), lib)
    assert result.ok
    return result.pose


def test_crouch_reads_knee_flexion_118(skeleton, crouch):
    read = anatomy.pose_anatomical(skeleton, crouch.angles)
    posed = forward_pose(skeleton, crouch)
    where = named_positions(skeleton, posed)
    for side in "LR":
        assert read[f"{side}KNEE"]["flexion"] == pytest.approx(118, abs=1e-9)
        # the same from the figure's joints: the angle between the thigh and the shank
        thigh = where[f"{side}KNEE"] - where[f"{side}HIP"]
        shank = where[f"{side}ANKLE"] - where[f"{side}KNEE"]
        bend = np.degrees(np.arccos(thigh @ shank / np.linalg.norm(thigh) / np.linalg.norm(shank)))
        assert bend == pytest.approx(118, abs=1e-6)
        assert read[f"{side}HIP"]["flexion"] == pytest.approx(100, abs=1e-9)


def test_a_joint_of_another_figure_has_no_anatomical_reading(skeleton):
    from aohm.io.bvh import load_bvh
    from tests.conftest import BVH_DIR

    capture = load_bvh(BVH_DIR / "mocapbank_19joints.bvh").skeleton
    assert anatomy.pose_anatomical(capture, Pose.initial(capture).angles) == {}
    with pytest.raises(ValueError, match="no anatomical reading"):
        anatomy.anatomical(capture, 0, [0, 0, 0])


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_a_mirrored_pose_reads_the_same_on_the_other_side(skeleton, seed):
    """Each side's axes are the other's mirror image, so the mirror of a pose (aohm.model.mirror,
    which knows nothing of anatomy) reads left as right: flexion, abduction and internal rotation
    keep their values; the trunk and head keep their flexion and change the sign of their bending
    and rotation."""
    from aohm.model.mirror import mirror_pose

    rng = np.random.default_rng(seed)
    pose = Pose.initial(skeleton)
    for j in range(len(skeleton)):
        c = anatomy.convention(skeleton, j)
        values = rng.uniform(-30, 30, len(c.words))
        while not joint_limit_mask(skeleton, j, anatomy.states_from_anatomical(skeleton, j, values)[None])[0]:
            values = values / 2  # inside the joint's limits (the mirror refuses a state outside)
        pose.angles[j] = anatomy.states_from_anatomical(skeleton, j, values)
    before = anatomy.pose_anatomical(skeleton, pose.angles)
    after = anatomy.pose_anatomical(skeleton, mirror_pose(skeleton, pose).angles)
    for name, axes in before.items():
        other = {"L": "R", "R": "L"}.get(name[0], "") + name[1:] if name[0] in "LR" else name
        for word, v in axes.items():
            sign = -1 if other == name and word in ("bending", "rotation") else 1
            assert after[other][word] == pytest.approx(sign * v, abs=1e-7), (name, word)
