"""Both feet planted on any figure: the legs found by structure, free legs, the root lowered."""

from __future__ import annotations

import functools
import re

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aohm.interp import inbetween
from aohm.interp.contacts import contacts
from aohm.interp.legs import legs, two_bone
from aohm import DATA_DIR
from aohm.io.figure import build_skeleton
from aohm.kinematics.dls import solve_dls
from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.pose import Pose

from .test_stage_two import _crouch

#: The default figure's joints under names no rule could guess (and no L/R prefix).
RENAMED = {
    "WAIST": "pelvis",
    "UPPERTORSO": "chest",
    "THROAT": "collar",
    "NECK": "nape",
    "LCLAVICLE": "clav_a",
    "LSHOULDER": "arm_a",
    "LELBOW": "forearm_a",
    "LWRIST": "hand_a",
    "RCLAVICLE": "clav_b",
    "RSHOULDER": "arm_b",
    "RELBOW": "forearm_b",
    "RWRIST": "hand_b",
    "LHIP": "thigh_a",
    "LKNEE": "shin_a",
    "LANKLE": "foot_a",
    "RHIP": "thigh_b",
    "RKNEE": "shin_b",
    "RANKLE": "foot_b",
}

MIXAMO = "mixamo_55joints.bvh"


def _renamed_figure():
    text = (DATA_DIR / "joint.file").read_text()
    pattern = re.compile(r"\b(" + "|".join(RENAMED) + r")\b")
    return build_skeleton(pattern.sub(lambda m: RENAMED[m.group(1)], text), "renamed/joint.file")


def _leg_names(sk):
    return [(sk.effector_names[g.effector], sk.names[g.upper], sk.names[g.middle], sk.names[g.end]) for g in legs(sk)]


@functools.lru_cache(maxsize=1)
def _load(path):
    from aohm.io.bvh import load_bvh

    return load_bvh(path)


def _mixamo(bvh_dir):
    """The capture (read once; tests copy what they change)."""
    return _load(bvh_dir / MIXAMO)


def test_the_default_figure_s_legs_are_hip_knee_ankle(skeleton):
    assert _leg_names(skeleton) == [
        ("LANKLE.end", "LHIP", "LKNEE", "LANKLE"),
        ("RANKLE.end", "RHIP", "RKNEE", "RANKLE"),
    ]
    assert all(g.analytic for g in legs(skeleton))


def test_a_figure_without_legs_has_none(arm_skeleton):
    assert legs(arm_skeleton) is None


def test_renamed_joints_get_the_same_legs_and_the_same_both_feet_inbetweens(skeleton):
    renamed = _renamed_figure()
    assert renamed.names == tuple(RENAMED[n] for n in skeleton.names)
    assert _leg_names(renamed) == [
        ("foot_a.end", "thigh_a", "shin_a", "foot_a"),
        ("foot_b.end", "thigh_b", "shin_b", "foot_b"),
    ]
    film, planted = _crouch(skeleton)
    twin = Film(renamed, film.roots.copy(), film.angles.copy(), film.keys.copy())
    out, report = inbetween(film, 9)
    out2, report2 = inbetween(twin, 9)
    assert report2.said == ["both feet held"] and report2.planted == [("left foot", "right foot")]
    np.testing.assert_array_equal(out2.angles, out.angles)
    np.testing.assert_array_equal(out2.roots, out.roots)
    ends = forward(renamed, out2.roots, out2.angles).effectors[:, [3, 4]]
    assert np.linalg.norm(ends - planted, axis=-1).max() < 1e-6


def test_the_mixamo_capture_s_legs_end_at_the_toes(bvh_dir):
    sk = _mixamo(bvh_dir).skeleton
    assert _leg_names(sk) == [
        ("mixamorig:RightToeBase.end", "mixamorig:RightUpLeg", "mixamorig:RightLeg", "mixamorig:RightFoot"),
        ("mixamorig:LeftToeBase.end", "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot"),
    ]
    assert not any(g.analytic for g in legs(sk))  # BVH knees are free joints: two-bone solve


def _mixamo_crouch(film, drop=6.0, forward_cm=4.0):
    """Key 1: the capture's first frame (both feet on the floor). Key 2: the body lowered and
    moved forward, the feet put back by damped least squares (an independent solver) on both
    ankles and both toe ends."""
    sk = film.skeleton
    root1, a1 = film.roots[0].copy(), film.angles[0].copy()
    p1 = forward(sk, root1, a1)
    toes = [sk.effector_names.index(n) for n in ("mixamorig:LeftToeBase.end", "mixamorig:RightToeBase.end")]
    goals = {n: p1.positions[sk.index[n]] for n in ("mixamorig:LeftFoot", "mixamorig:RightFoot")}
    goals.update({sk.effector_names[e]: p1.effectors[e] for e in toes})
    root2 = root1 + [0.0, -drop, forward_cm]
    solved = solve_dls(sk, Pose(root2, a1.copy()), goals, move_root=False)
    assert solved.converged and max(solved.distances.values()) < 1e-8
    keys = Film(sk, np.stack([root1, root2]), np.stack([a1, solved.pose.angles]), np.ones(2, bool))
    return keys, toes, p1.effectors[toes]


def test_both_feet_of_the_mixamo_capture_stay_planted(bvh_dir):
    film, toes, planted = _mixamo_crouch(_mixamo(bvh_dir))
    sk = film.skeleton
    out, report = inbetween(film, 9)
    assert report.said[0].startswith("both feet")
    assert set(report.planted[0]) == {"left foot", "right foot"}
    posed = forward(sk, out.roots, out.angles)
    slide = np.linalg.norm(posed.effectors[:, toes] - planted, axis=-1).max()
    assert slide < 1e-6 and abs(report.foot_slide_cm[0] - slide) < 1e-9
    loose, _ = inbetween(film, 9, stage2=False)
    stage1 = forward(sk, loose.roots, loose.angles)
    assert np.linalg.norm(stage1.effectors[:, toes] - planted, axis=-1).max() > 0.3
    # the knees stay near where stage 1 put them (same side, no flip), the body on eq. 6
    knees = [sk.index[n] for n in ("mixamorig:LeftLeg", "mixamorig:RightLeg")]
    assert np.linalg.norm(posed.positions[:, knees] - stage1.positions[:, knees], axis=-1).max() < 5.0
    np.testing.assert_allclose(out.roots, loose.roots, atol=1e-12)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**31), stretch=st.floats(0.3, 0.999))
def test_two_bone_puts_a_free_ankle_on_a_reachable_goal(bvh_dir, seed, stretch):
    film = _mixamo(bvh_dir)
    sk = film.skeleton
    rng = np.random.default_rng(seed)
    rows = rng.integers(0, len(film), 8)
    leg = legs(sk)[rng.integers(0, 2)]
    posed = forward(sk, film.roots[rows], film.angles[rows])
    hip = posed.positions[:, leg.upper]
    d = rng.normal(size=(8, 3)) - [0.0, 2.0, 0.0]  # mostly downwards
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    lo = abs(leg.upper_length - leg.lower_length)
    goals = hip + d * (lo + stretch * (leg.reach - lo))
    angles, reached = two_bone(sk, leg, film.roots[rows], film.angles[rows], goals)
    assert reached.all()
    after = forward(sk, film.roots[rows], angles)
    np.testing.assert_allclose(after.positions[:, leg.end], goals, atol=1e-8)
    # only the hip and knee turned; segment lengths are the figure's (forward kinematics)
    others = np.ones(len(sk), bool)
    others[[leg.upper, leg.middle]] = False
    np.testing.assert_array_equal(angles[:, others], film.angles[rows][:, others])


def test_two_bone_points_a_stretched_leg_at_a_goal_out_of_reach(bvh_dir):
    film = _mixamo(bvh_dir)
    sk = film.skeleton
    leg = legs(sk)[0]
    posed = forward(sk, film.roots[:5], film.angles[:5])
    hip = posed.positions[:, leg.upper]
    goals = hip + [[0.0, -1.3 * leg.reach, 10.0]]
    angles, reached = two_bone(sk, leg, film.roots[:5], film.angles[:5], goals)
    assert not reached.any()
    p = forward(sk, film.roots[:5], angles).positions
    ankle, knee = p[:, leg.end], p[:, leg.middle]
    np.testing.assert_allclose(np.linalg.norm(ankle - hip, axis=1), leg.reach, atol=1e-8)
    towards = (goals - hip) / np.linalg.norm(goals - hip, axis=1, keepdims=True)
    np.testing.assert_allclose((ankle - hip) / leg.reach, towards, atol=1e-8)
    np.testing.assert_allclose(np.linalg.norm(np.cross(knee - hip, towards), axis=1), 0.0, atol=1e-6)


def _stepping_film(skeleton):
    """Four keys: standing (twice, knees soft, the second 5 mm forward), then stepped 60 cm
    forward and 15 cm lower (twice). The spline through them without clamped tangents swings the
    body up and back between the first two keys, further than the legs reach the held feet."""
    a = np.broadcast_to(skeleton.rest_state, (4, len(skeleton), 3)).copy()
    for side in ("LKNEE", "RKNEE"):
        a[:, skeleton.index[side], 0] = 10.0
    roots = np.broadcast_to(skeleton.rest_root() - [0.0, 1.0, 0.0], (4, 3)).copy()
    roots[1] += [0.0, 0.0, 0.5]  # within the contact tolerance: the feet stay held
    roots[2:] += [0.0, -15.0, 60.0]
    return Film(skeleton, roots, a, np.ones(4, bool))


def _feet_off_their_line(sk, film, a, b):
    """Largest distance of either foot's end, in frames a..b, from the segment between its
    positions at frames a and b (where a held foot must stay)."""
    feet = [e for e, n in enumerate(sk.effector_names) if n in ("LANKLE.end", "RANKLE.end")] or [
        c.effector for c in contacts(sk) if c.foot
    ]
    p = forward(sk, film.roots[a : b + 1], film.angles[a : b + 1]).effectors[:, feet]  # (n, 2, 3)
    ab = p[-1] - p[0]
    t = np.clip(np.sum((p - p[0]) * ab, axis=-1) / np.maximum(np.sum(ab * ab, axis=-1), 1e-300), 0, 1)
    return float(np.linalg.norm(p - (p[0] + t[..., None] * ab), axis=-1).max())


def test_the_root_is_lowered_just_enough_for_both_legs_to_reach(skeleton):
    film = _stepping_film(skeleton)
    out, report = inbetween(film, 9, "spline", clamp=False)
    kept, unlowered = inbetween(film, 9, "spline", lower_root=False, clamp=False)
    assert report.said[0].startswith("both feet") and unlowered.said[0].startswith("both feet")
    feet = [skeleton.effector_names.index(n) for n in ("LANKLE.end", "RANKLE.end")]
    planted = forward(skeleton, film.roots[0], film.angles[0]).effectors[feet]
    gap = slice(0, 11)
    slide = lambda f: np.linalg.norm(
        forward(skeleton, f.roots[gap], f.angles[gap]).effectors[:, feet] - planted, axis=-1
    ).max()
    assert unlowered.foot_slide_cm[0] > 1.0 and slide(kept) > 1.0  # too far without lowering
    assert _feet_off_their_line(skeleton, out, 0, 10) < 1e-6
    # only the root's height changed, only at the reported frames, by at most the reported drop
    lowered = np.array(report.lowered_frames) - 1
    assert len(lowered) and set(lowered) <= set(range(1, 10))
    np.testing.assert_array_equal(out.roots[:, [0, 2]], kept.roots[:, [0, 2]])
    drop = kept.roots[:, 1] - out.roots[:, 1]
    assert (drop[lowered] > 0).all() and (np.delete(drop, lowered) == 0).all()
    assert abs(drop.max() - report.root_lowered_cm[0]) < 1e-12 and unlowered.root_lowered_cm == [0.0] * 3
    # just enough: at every lowered frame one leg is at full stretch (hip to ankle = thigh + shank)
    p = forward(skeleton, out.roots, out.angles).positions
    full = max(g.reach for g in legs(skeleton))
    stretch = np.max([np.linalg.norm(p[lowered, g.end] - p[lowered, g.upper], axis=-1) for g in legs(skeleton)], axis=0)
    np.testing.assert_allclose(stretch, full, rtol=1e-6)


def test_arms_hanging_below_the_root_are_not_legs(skeleton):
    # the default figure without its legs: its hands hang below the waist, but from shoulders
    # above it, so the figure has no legs (and no both-feet rule)
    text = (DATA_DIR / "joint.file").read_text()
    blocks = re.split(r"(?m)^(?=joint )", text)
    kept = "".join(b for b in blocks if not re.match(r"joint [LR](HIP|KNEE|ANKLE)\b", b))
    sk = build_skeleton(kept, "armsonly/joint.file")
    hands = [sk.effector_names.index(n) for n in ("LWRIST.end", "RWRIST.end")]
    ends = forward(sk, sk.rest_root(), sk.rest_state).effectors
    assert (ends[hands, 1] < sk.rest_root()[1]).all()
    assert legs(sk) is None


def test_a_knee_that_cannot_straighten_is_lowered_to_its_own_farthest_reach(skeleton):
    # knees limited to 5°..140°: the farthest the ankle gets from the hip is the law of cosines
    # at 5°, and the root comes down until the farther leg is exactly there
    text = (DATA_DIR / "joint.file").read_text()
    text = re.sub(r"(joint [LR]KNEE parent [LR]HIP(?:\n.*?)*?\n    theta     )0 140", r"\g<1>5 140", text)
    sk = build_skeleton(text, "stiffknees/joint.file")
    assert sk.limits[sk.index["LKNEE"]].theta.lo == 5.0 and sk.limits[sk.index["RKNEE"]].theta.lo == 5.0
    leg = legs(sk)[0]
    a, b = leg.upper_length, leg.lower_length
    assert abs(leg.max_reach - np.sqrt(a * a + b * b + 2 * a * b * np.cos(np.radians(5.0)))) < 1e-9
    film = _stepping_film(sk)
    out, report = inbetween(film, 9, "spline", clamp=False)
    assert report.said[0].startswith("both feet") and report.root_lowered_cm[0] > 0
    assert _feet_off_their_line(sk, out, 0, 10) < 1e-6
    lowered = np.array(report.lowered_frames) - 1
    p = forward(sk, out.roots, out.angles).positions
    stretch = np.max([np.linalg.norm(p[lowered, g.end] - p[lowered, g.upper], axis=-1) for g in legs(sk)], axis=0)
    np.testing.assert_allclose(stretch, leg.max_reach, rtol=1e-6)


def test_leg_pose_with_shifts_follows_the_moved_offsets(skeleton):
    # P_j = P_parent + W_parent · (offset_j + shift_j), per frame or one for all; None is none
    import copy

    from aohm.interp.legs import leg_pose

    sk = skeleton
    rng = np.random.default_rng(5)
    n = 4
    roots = sk.rest_root() + rng.uniform(-10, 10, (n, 3))
    angles = sk.rest_state + rng.uniform(-30, 30, (n, len(sk), 3)) * sk.free
    for leg in legs(sk):
        c = list(leg.chain)
        plain = leg_pose(sk, leg, roots, angles)
        np.testing.assert_array_equal(
            plain.positions, leg_pose(sk, leg, roots, angles, np.zeros((len(sk), 3))).positions
        )
        for shifts in (rng.uniform(-4, 4, (n, len(sk), 3)), rng.uniform(-4, 4, (len(sk), 3))):
            got = leg_pose(sk, leg, roots, angles, shifts)
            for f in range(n):
                moved = copy.copy(sk)
                moved.offsets = sk.offsets + (shifts[f] if shifts.ndim == 3 else shifts)
                posed = forward(moved, roots[f], angles[f])
                assert np.allclose(got.positions[f], posed.positions[c], atol=1e-9)
                assert np.allclose(got.rotations[f], posed.rotations[c], atol=1e-12)
                assert np.allclose(got.effector[f], posed.effectors[leg.effector], atol=1e-9)


def test_two_bone_with_shifted_knees_and_ankles_lands_on_the_goal(bvh_dir):
    # a capture's translating joints: the shifted thigh and shank are the lengths the law of
    # cosines needs; checked by forward kinematics of the figure with the moved offsets
    import copy

    film = _mixamo(bvh_dir)
    sk = film.skeleton
    rng = np.random.default_rng(11)
    rows = np.arange(6)
    shifts = rng.uniform(-2, 2, (6, len(sk), 3))
    for leg in legs(sk):
        moved = [copy.copy(sk) for _ in rows]
        for f, m in enumerate(moved):
            m.offsets = sk.offsets + shifts[f]
        hip = np.array([forward(m, film.roots[f], film.angles[f]).positions[leg.upper] for f, m in enumerate(moved)])
        goals = hip + [0.0, -0.8 * leg.reach, 5.0]
        angles, reached = two_bone(sk, leg, film.roots[rows], film.angles[rows], goals, shifts)
        assert reached.all()
        for f, m in enumerate(moved):
            np.testing.assert_allclose(forward(m, film.roots[f], angles[f]).positions[leg.end], goals[f], atol=1e-8)
