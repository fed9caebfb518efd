"""Every system command, applied to the initial orientation, gives the pose its name says:
checked on world joint positions (forward kinematics) and within the joint limits."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model.pose import Pose, limit_mask
from aohm.motion.command import MenuCommand, apply_command
from aohm.motion.library import load_library

LIB, ERRORS = load_library(user_path=False)
D = np.radians


@pytest.fixture(scope="module")
def poses(skeleton):
    out = {}
    for name in LIB.system_names():
        r = apply_command(skeleton, Pose.initial(skeleton), LIB.get(name), LIB)
        out[name] = (r, named_positions(skeleton, forward_pose(skeleton, r.pose)))
    return out


@pytest.fixture(scope="module")
def rest(skeleton):
    return named_positions(skeleton, forward_pose(skeleton, Pose.initial(skeleton)))


@pytest.mark.parametrize("name", LIB.system_names())
def test_every_system_command_runs_whole_stays_in_limits_and_above_ground(skeleton, poses, name):
    r, pos = poses[name]
    assert r.refused == []
    assert limit_mask(skeleton, r.pose.angles).all()
    assert min(p[1] for p in pos.values()) > -0.05  # nothing sinks into the ground (y = 0)


def _angle_deg(u, v):
    u, v = np.asarray(u, float), np.asarray(v, float)
    return np.degrees(np.arccos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v), -1, 1)))


def test_step_right_the_issues_check(poses):
    _, p = poses["STEP-RIGHT"]
    assert p["RANKLE"][2] - p["LANKLE"][2] >= 20  # right ankle ≥ 20 cm ahead of the left
    assert p["RANKLE"][1] > 8  # and above the ground
    assert p["LWRIST"][2] > p["RWRIST"][2]  # arms swing contralaterally


def test_step_right_segments_swing_as_the_thesis_says(poses, rest):
    _, p = poses["STEP-RIGHT"]
    thigh = p["RKNEE"] - p["RHIP"]
    shank = p["RANKLE"] - p["RKNEE"]
    # thigh forward ~70° from hanging down, in the sagittal plane
    assert np.degrees(np.arctan2(thigh[2], -thigh[1])) == pytest.approx(70, abs=0.05)
    assert abs(thigh[0]) < 1e-3
    assert _angle_deg(thigh, shank) == pytest.approx(60, abs=0.05)  # knee bent 60°
    trunk = p["THROAT"] - p["UPPERTORSO"]
    assert np.degrees(np.arctan2(trunk[2], trunk[1])) == pytest.approx(15, abs=0.05)  # leans 15°
    for side, sign in (("L", 1), ("R", -1)):
        up = p[f"{side}ELBOW"] - p[f"{side}SHOULDER"]
        fore = p[f"{side}WRIST"] - p[f"{side}ELBOW"]
        # upper arm swing measured against the trunk: leaning 15° forward tips a hanging arm
        # 15° back in the world, so the swing relative to the trunk is the world angle + 15°
        swing = np.degrees(np.arctan2(up[2], -up[1])) + 15
        assert swing == pytest.approx(sign * 30, abs=0.05)
        assert _angle_deg(up, fore) == pytest.approx(35, abs=0.05)  # elbows bent


def test_step_left_mirrors_step_right(poses):
    _, r = poses["STEP-RIGHT"]
    _, l = poses["STEP-LEFT"]
    mirror = np.array([-1.0, 1.0, 1.0])
    for name in ("ANKLE", "KNEE", "WRIST", "ELBOW"):
        assert np.allclose(l["L" + name], r["R" + name] * mirror, atol=0.02)


def test_sit_thighs_level_shanks_vertical_feet_on_the_ground(poses):
    _, p = poses["SIT"]
    for s in "LR":
        assert p[f"{s}KNEE"][1] == pytest.approx(p[f"{s}HIP"][1], abs=0.05)
        assert p[f"{s}ANKLE"][2] == pytest.approx(p[f"{s}KNEE"][2], abs=0.05)
        assert p[f"{s}ANKLE.end"][1] == pytest.approx(0, abs=0.05)


def test_kneel_right_knee_down_left_foot_flat(poses):
    _, p = poses["KNEEL"]
    assert p["RKNEE"][1] < 8
    assert p["LANKLE.end"][1] == pytest.approx(0, abs=0.05) and p["LANKLE"][1] == pytest.approx(8, abs=0.05)
    assert p["LKNEE"][1] == pytest.approx(p["LHIP"][1], abs=0.05)  # left thigh level
    assert p["RANKLE"][2] < p["RKNEE"][2] - 30  # right shank back


def test_bow_trunk_forward_45_head_lower(poses, rest):
    _, p = poses["BOW"]
    trunk = p["THROAT"] - p["UPPERTORSO"]
    assert np.degrees(np.arctan2(trunk[2], trunk[1])) == pytest.approx(45, abs=0.05)
    assert p["NECK.end"][1] < rest["NECK.end"][1] - 20
    assert p["RANKLE"] == pytest.approx(rest["RANKLE"])


def test_crouch_feet_stay_body_low(poses, rest):
    _, p = poses["CROUCH"]
    for s in "LR":
        assert np.allclose(p[f"{s}ANKLE"], rest[f"{s}ANKLE"], atol=0.05)
        assert np.allclose(p[f"{s}ANKLE.end"], rest[f"{s}ANKLE.end"], atol=0.05)  # feet flat
    assert p["WAIST"][1] < 50


def test_jump_takeoff_on_the_toes_arms_up(poses, rest):
    _, p = poses["JUMP-TAKEOFF"]
    for s in "LR":
        assert np.allclose(p[f"{s}ANKLE.end"], rest[f"{s}ANKLE.end"], atol=0.05)  # toes where they were
        assert p[f"{s}ANKLE"][1] > rest[f"{s}ANKLE"][1] + 5  # heels up
        assert p[f"{s}WRIST"][1] > p["NECK.end"][1]  # hands above the head


def test_raise_arms_hands_above_the_head(poses):
    _, p = poses["RAISE-ARMS"]
    for s in "LR":
        assert p[f"{s}WRIST.end"][1] > p["NECK.end"][1] + 20


def test_wave_right_forearm_up_left_arm_down(poses, rest):
    _, p = poses["WAVE-RIGHT"]
    up = p["RELBOW"] - p["RSHOULDER"]
    fore = p["RWRIST"] - p["RELBOW"]
    assert up[0] < -25 and abs(up[1]) < 10  # upper arm out to the right side
    assert fore[1] > 25  # forearm up
    assert np.allclose(p["LWRIST"], rest["LWRIST"])


def test_point_forward_arm_straight_ahead(poses):
    _, p = poses["POINT-FORWARD"]
    d = p["RWRIST.end"] - p["RSHOULDER"]
    assert d[1] == pytest.approx(0, abs=0.05) and d[0] == pytest.approx(0, abs=0.05) and d[2] > 70


def test_t_pose_arms_level_to_the_sides(poses):
    _, p = poses["T-POSE"]
    for s, sign in (("L", 1), ("R", -1)):
        d = p[f"{s}WRIST.end"] - p[f"{s}SHOULDER"]
        assert sign * d[0] > 70 and abs(d[1]) < 0.05 and abs(d[2]) < 0.05


def test_hands_on_hips(poses):
    _, p = poses["HANDS-ON-HIPS"]
    for s, sign in (("L", 1), ("R", -1)):
        w = p[f"{s}WRIST"]
        assert 95 < w[1] < 110 and 10 < sign * w[0] < 22 and abs(w[2]) < 8  # at the hip's side
        assert sign * p[f"{s}ELBOW"][0] > 25  # elbows out


@pytest.mark.parametrize("name,sign", [("TURN-LEFT", 1), ("TURN-RIGHT", -1)])
def test_turns_rotate_the_whole_body_a_quarter(poses, rest, name, sign):
    _, p = poses[name]
    # every point turns 90° about the vertical through the root: forward (+Z) goes to ±X
    for k in ("RANKLE.end", "LWRIST", "NECK.end", "RSHOULDER"):
        v0 = rest[k] - rest["WAIST"]
        v1 = p[k] - p["WAIST"]
        assert np.allclose(v1, [sign * v0[2], v0[1], -sign * v0[0]], atol=1e-9)


def test_reach_forward_puts_both_hands_45_ahead_and_30_up(poses, rest, skeleton):
    r, p = poses["REACH-FORWARD"]
    # the trunk lean comes first, so the goal is taken from the leaned position: order matters
    lean = apply_command(
        skeleton, Pose.initial(skeleton), MenuCommand("LEAN", False, LIB.get("REACH-FORWARD").operations[:2]), LIB
    ).pose
    before = named_positions(skeleton, forward_pose(skeleton, lean))
    for s in "LR":
        assert np.allclose(p[f"{s}WRIST"], before[f"{s}WRIST"] + [0, 30, 45], atol=1e-3)


def test_stand_returns_to_the_initial_orientation(skeleton):
    bent = apply_command(skeleton, Pose.initial(skeleton), LIB.get("CROUCH"), LIB).pose
    back = apply_command(skeleton, bent, LIB.get("STAND"), LIB).pose
    assert np.allclose(back.angles, Pose.initial(skeleton).angles, atol=1e-9)


def test_step_left_after_step_right_puts_the_right_leg_back_under_the_body(skeleton, rest):
    """The steps alternate: each sets the other leg straight, so a film of STEP-RIGHT then
    STEP-LEFT stands on one foot at a time instead of lifting both legs."""
    right = apply_command(skeleton, Pose.initial(skeleton), LIB.get("STEP-RIGHT"), LIB).pose
    left = apply_command(skeleton, right, LIB.get("STEP-LEFT"), LIB).pose
    at = named_positions(skeleton, forward_pose(skeleton, left))
    assert np.allclose(at["RANKLE"], rest["RANKLE"], atol=1e-9)
    assert np.allclose(at["RKNEE"], rest["RKNEE"], atol=1e-9)
    assert at["LANKLE"][2] > rest["LANKLE"][2] + 20 and at["LANKLE"][1] > rest["LANKLE"][1]
