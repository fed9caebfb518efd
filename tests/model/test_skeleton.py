import numpy as np
import pytest

from aohm.errors import UnknownJoint
from aohm.kinematics.fk import forward_pose
from aohm.model import Pose, limit_mask

# The thesis's table of motion types (docs/design.md section 3), by joint kind
THESIS_MOTIONS = {
    "ANKLE": ("spherical",),
    "CLAVICLE": ("spherical",),
    "ELBOW": ("flexion", "twist"),
    "HIP": ("spherical", "twist"),
    "KNEE": ("flexion", "twist"),
    "NECK": ("flexion", "twist"),
    "SHOULDER": ("spherical", "twist"),
    "THROAT": ("spherical",),
    "UPPERTORSO": ("spherical", "twist"),
    "WAIST": ("spherical", "twist"),
    "WRIST": ("spherical",),
}


def test_default_figure_has_the_18_joints_of_the_thesis(skeleton):
    assert len(skeleton) == 18 and skeleton.root == "WAIST"
    expected = {
        "WAIST",
        "UPPERTORSO",
        "THROAT",
        "NECK",
        "LCLAVICLE",
        "RCLAVICLE",
        "LSHOULDER",
        "RSHOULDER",
        "LELBOW",
        "RELBOW",
        "LWRIST",
        "RWRIST",
        "LHIP",
        "RHIP",
        "LKNEE",
        "RKNEE",
        "LANKLE",
        "RANKLE",
    }
    assert set(skeleton.names) == expected
    assert skeleton.parent_of("LWRIST") == "LELBOW" and skeleton.parent_of("LHIP") == "WAIST"
    assert skeleton.parent_of("LCLAVICLE") == "THROAT" and skeleton.parent_of("NECK") == "THROAT"
    for name in skeleton.names:
        kind = name[1:] if name[0] in "LR" and name[1:] in THESIS_MOTIONS else name
        assert skeleton.motions[skeleton.index[name]] == THESIS_MOTIONS[kind], name


def test_end_effectors_and_proportions(skeleton):
    assert set(skeleton.effector_names) == {"NECK.end", "LWRIST.end", "RWRIST.end", "LANKLE.end", "RANKLE.end"}
    assert skeleton.height == pytest.approx(175.0)
    seg = dict(zip(skeleton.names, skeleton.segment_lengths))
    assert seg["LSHOULDER"] == pytest.approx(31) and seg["LELBOW"] == pytest.approx(26)
    assert seg["LHIP"] == pytest.approx(43) and seg["LKNEE"] == pytest.approx(42)
    assert seg["LSHOULDER"] == seg["RSHOULDER"]


def test_initial_orientation_is_the_identity_and_inside_every_limit(skeleton):
    pose = Pose.initial(skeleton)
    posed = forward_pose(skeleton, pose)
    assert np.allclose(posed.positions, skeleton.rest_positions, atol=1e-12)
    assert np.allclose(posed.rotations, np.eye(3), atol=1e-12)
    assert limit_mask(skeleton, pose.angles).all()


def test_the_figure_is_left_right_symmetric(skeleton):
    mirror = np.array([-1, 1, 1])
    for name in skeleton.names:
        if name.startswith("L"):
            r = "R" + name[1:]
            assert np.allclose(
                skeleton.rest_positions[skeleton.index[name]] * mirror, skeleton.rest_positions[skeleton.index[r]]
            )


def test_any_tree_loads(arm_skeleton):
    assert arm_skeleton.names == ("TORSO", "SHOULDER", "ELBOW", "WRIST")
    assert arm_skeleton.effector_names == ("WRIST.end",)
    assert arm_skeleton.free.tolist()[0] == [False, False, True]  # a twist-only joint
    assert limit_mask(arm_skeleton, Pose.initial(arm_skeleton).angles).all()


def test_unknown_joint_is_a_typed_error(skeleton):
    with pytest.raises(UnknownJoint, match="LFOOT"):
        skeleton.joint_index("LFOOT")
