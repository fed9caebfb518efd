"""Inbetweens an animator keeps: holds, held contacts, the floor, the short way, the
clamped spline — on the default figure and on a small legs-only figure, in every mode."""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aohm import DATA_DIR
from aohm.interp import MODES, inbetween
from aohm.interp.check import check_film
from aohm.interp.contacts import contacts
from aohm.interp.legs import leg_pose
from aohm.interp.stage_two import hold_limb, reach_limb
from aohm.io.figure import build_skeleton
from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.pose import Pose, limit_mask
from aohm.model.rotation import direction
from aohm.motion.command import apply_command
from aohm.motion.library import load_library

from .helpers import great_circle_inside, in_limit_states, key_film

ROTATION_MODES = ("slerp", "spline")


@pytest.fixture(scope="module")
def legs_only():
    """The default figure with its trunk, arms and head taken away: WAIST and two legs."""
    text = (DATA_DIR / "joint.file").read_text()
    blocks = re.split(r"(?m)^(?=joint )", text)
    keep = "".join(
        b for b in blocks if not b.startswith("joint ") or re.match(r"joint (WAIST|[LR](HIP|KNEE|ANKLE))\b", b)
    )
    keep = re.sub(r"(?m)^    axis      UPPERTORSO.*\n", "", keep)  # the waist's segment: its first leg
    return build_skeleton(keep, "legsonly/joint.file")


@pytest.fixture(scope="module")
def library(skeleton):
    lib, _ = load_library(user_path=False, skeleton=skeleton)
    return lib


def _command_pose(skeleton, library, name):
    return apply_command(skeleton, Pose.initial(skeleton), library.get(name), library).pose


def _film(skeleton, poses):
    return Film(skeleton, np.stack([p.root for p in poses]), np.stack([p.angles for p in poses]))


# --- 1. holds and "stage 2 never changes a pose that already meets its constraints" ----------

POLICIES = ("closest", "largest", 25.0, "pole")


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**31), policy=st.sampled_from(POLICIES))
def test_reaching_for_a_limbs_own_end_returns_the_same_states(skeleton, seed, policy):
    rng = np.random.default_rng(seed)
    n = 30
    angles = in_limit_states(skeleton, rng, n)
    for c in contacts(skeleton):
        angles[:5, c.limb.middle, 0] = 0.0  # straight limbs too
    roots = np.broadcast_to(skeleton.rest_root(), (n, 3)).copy()
    for c in contacts(skeleton):
        lp = leg_pose(skeleton, c.limb, roots, angles)
        ankle, end = lp.positions[:, c.limb.at(c.limb.end)], lp.effector
        swivel = lp.positions[:, c.limb.at(c.limb.middle)] + 50.0 if policy == "pole" else policy
        held = angles.copy()
        hold_limb(skeleton, roots, held, np.arange(n), c.limb, ankle, end, swivel)
        np.testing.assert_array_equal(held, angles)  # every policy: untouched
        # and the reach stage 2 uses itself (the frame's own bend side), asked for the end
        # where it already is, gives the same states back — for bent limbs: at full stretch the
        # law of cosines turns 1e-15 cm of rounding into 1e-8 rad, which is why hold_limb does
        # not ask the solver at all when the end is already there
        bent = np.flatnonzero(np.abs(angles[:, c.limb.middle, 0]) > 1e-2)
        solved = angles.copy()
        reach_limb(skeleton, roots, solved, bent, c.limb, ankle[bent])
        np.testing.assert_allclose(np.radians(solved), np.radians(angles), atol=1e-9, err_msg=c.name)


@pytest.mark.parametrize("mode", MODES)
def test_joints_equal_at_both_keys_do_not_move(skeleton, rng, mode):
    a = in_limit_states(skeleton, rng, 3, spread=40)
    same = [skeleton.index[n] for n in ("LSHOULDER", "RKNEE", "NECK", "WAIST", "LHIP")]
    a[1, same] = a[0, same]
    out, _ = inbetween(key_film(skeleton, a), 7, mode, stage2=False)
    gap1 = out.angles[:9, same]
    np.testing.assert_array_equal(gap1, np.broadcast_to(a[0, same], gap1.shape))


@pytest.mark.parametrize("mode", MODES)
def test_three_identical_standing_keys_hold_exactly(skeleton, mode):
    p = Pose.initial(skeleton)
    film = _film(skeleton, [p, p, p])
    out, report = inbetween(film, 6, mode)
    np.testing.assert_array_equal(out.angles, np.broadcast_to(p.angles, out.angles.shape))
    np.testing.assert_array_equal(out.roots, np.broadcast_to(p.root, out.roots.shape))
    assert check_film(out).clean


# --- 2. contacts ------------------------------------------------------------------------------------


def _feet_off(skeleton, film):
    """Largest distance of a foot, in any inbetween of the first gap, from its first key."""
    feet = [c.effector for c in contacts(skeleton) if c.foot]
    eff = forward(skeleton, film.roots, film.angles).effectors[:, feet]
    return float(np.linalg.norm(eff - eff[0], axis=-1).max())


@pytest.mark.parametrize("mode", MODES)
def test_stand_to_crouch_holds_both_feet_with_zero_slide(skeleton, library, mode):
    film = _film(skeleton, [Pose.initial(skeleton), _command_pose(skeleton, library, "CROUCH")])
    out, report = inbetween(film, 10, mode)
    assert report.said == ["both feet held"]
    assert _feet_off(skeleton, out) < 0.01  # the command's own keys differ by 0.006 cm
    flags = check_film(out)
    assert flags.clean, flags.as_dict()


def _lowered(sk, drop, tilt=0.0):
    """Two keys of a legs-only figure: standing, and the body lowered ``drop`` cm with the legs
    re-solved so the feet stay (each foot pitched by ``tilt`` degrees about its toe)."""
    rest = Pose.initial(sk)
    posed = forward(sk, rest.root, rest.angles)
    low = rest.copy()
    low.root = rest.root + [0.0, -drop, 0.0]
    for c in contacts(sk):
        toe = posed.effectors[c.effector]
        ankle = posed.positions[c.limb.end]
        v = ankle - toe
        t = np.radians(tilt)  # pitch the foot about the toe, in the y-z plane
        v = np.array([v[0], v[1] * np.cos(t) + v[2] * np.sin(t), -v[1] * np.sin(t) + v[2] * np.cos(t)])
        angles = low.angles[None].copy()
        hold_limb(sk, low.root[None], angles, np.arange(1), c.limb, (toe + v)[None], toe[None])
        low.angles = angles[0]
    return _film(sk, [rest, low])


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("tilt", [0.0, 12.0])
def test_a_small_figure_lowered_keeps_its_feet_and_turns_them_about_the_toes(legs_only, mode, tilt):
    film = _lowered(legs_only, 6.0, tilt)
    toes = [c.effector for c in contacts(legs_only)]
    keys = forward(legs_only, film.roots, film.angles).effectors[:, toes]
    assert np.abs(keys[1] - keys[0]).max() < 1e-3
    out, report = inbetween(film, 9, mode)
    assert report.said == ["both feet held"]
    posed = forward(legs_only, out.roots, out.angles)
    np.testing.assert_allclose(posed.effectors[:, toes], np.broadcast_to(keys[0], (len(out), 2, 3)), atol=1e-3)
    # the ankle stays at its distance from the toe: the foot turns about the contact point
    ankles = posed.positions[:, [c.limb.end for c in contacts(legs_only)]]
    r = np.linalg.norm(ankles - posed.effectors[:, toes], axis=-1)
    np.testing.assert_allclose(r, np.broadcast_to(r[0], r.shape), atol=1e-3)
    assert limit_mask(legs_only, out.angles).all()


def test_only_hands_and_feet_are_contacts_and_the_report_names_them(skeleton):
    assert [c.name for c in contacts(skeleton)] == ["left foot", "right foot", "left hand", "right hand"]
    # the head end held in both keys is not a contact: nothing is translated to hold it
    a = np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)).copy()
    for name in ("LELBOW", "RELBOW"):
        a[1, skeleton.index[name], 0] = 40.0
    roots = np.stack([skeleton.rest_root(), skeleton.rest_root() + [0.0, 0.0, 30.0]])
    out, report = inbetween(key_film(skeleton, a, roots), 5)
    assert report.planted == [()] and report.said == ["a foot kept on the floor"]


# --- 3. the floor ------------------------------------------------------------------------------------


def test_the_first_film_of_the_readme_marches_in_place(skeleton, library):
    poses = [Pose.initial(skeleton)] + [_command_pose(skeleton, library, n) for n in ("STEP-RIGHT", "STEP-LEFT")]
    out, report = inbetween(_film(skeleton, poses), 12)
    assert report.said == ["left foot held", "a foot kept on the floor"]
    feet = [c for c in contacts(skeleton) if c.foot]
    posed = forward(skeleton, out.roots, out.angles)
    low = np.min(
        [np.minimum(posed.positions[:, c.limb.end, 1], posed.effectors[:, c.effector, 1]) for c in feet], axis=0
    )
    assert low.min() > -1e-6  # nothing under the floor
    assert low.max() < 1.0  # and some foot on it in every frame
    report = check_film(out)
    assert report.clean, report.as_dict()


@pytest.mark.parametrize("mode", MODES)
def test_a_swing_foot_is_lifted_out_of_the_floor(legs_only, mode):
    # the left leg stands (held); the right knee bends from straight to 90°: the foot turns
    # with the shank, so early in the gap stage 1 tips its toe into the floor; stage 2 lifts
    # it out with the right leg's reach, and leaves the left leg alone
    sk = legs_only
    right = next(c for c in contacts(sk) if c.name == "right foot")
    a = np.broadcast_to(sk.rest_state, (2, len(sk), 3)).copy()
    a[1, right.limb.middle, 0] = 90.0
    film = key_film(sk, a)
    toe = lambda f: forward(sk, f.roots, f.angles).effectors[:, right.effector, 1]
    loose, _ = inbetween(film, 9, mode, stage2=False)
    assert toe(film).min() > -1e-9 and toe(loose).min() < -1.0
    out, report = inbetween(film, 9, mode)
    assert report.said == ["left foot held"] and report.lifted_frames
    points = forward(sk, out.roots, out.angles)
    low = np.minimum(points.positions[:, right.limb.end, 1], points.effectors[:, right.effector, 1])
    assert low.min() > -1e-6
    left = next(c for c in contacts(sk) if c.name == "left foot")
    np.testing.assert_array_equal(out.angles[:, left.limb.upper], loose.angles[:, left.limb.upper])
    assert check_film(out).clean


# --- 4. the short way --------------------------------------------------------------------------------


@pytest.mark.parametrize("small", [False, True])
@pytest.mark.parametrize("mode", ROTATION_MODES)
def test_a_swing_between_two_keys_stays_on_the_great_circle(skeleton, legs_only, rng, mode, small):
    sk = legs_only if small else skeleton
    a = in_limit_states(sk, rng, 2, spread=45)
    out, report = inbetween(key_film(sk, a), 9, mode, stage2=False)
    corrected = {(f, j) for f, j in report.corrected}
    names = ("LHIP", "RHIP", "RANKLE") if small else ("LSHOULDER", "RHIP", "UPPERTORSO", "RANKLE")
    for name in names:
        j = sk.index[name]
        if not great_circle_inside(sk, j, a[0, j], a[1, j], 9):
            continue
        d0, d1 = (direction(*np.radians(a[k, j, :2])) for k in (0, 1))
        n = np.cross(d0, d1)
        n /= np.linalg.norm(n)
        d = direction(*np.radians(out.angles[:, j, :2].T))
        inside = [k for k in range(len(out)) if (k + 1, name) not in corrected]
        np.testing.assert_allclose(d[inside] @ n, 0.0, atol=1e-9, err_msg=name)


def test_linear_is_the_thesis_equation_and_detours(skeleton, library):
    # eq. 5 moves the right thigh through the (θ, φ) rectangle (φ −7.8° → −161°): the legs
    # cross on the way; the default swings it the short way and they do not
    poses = [_command_pose(skeleton, library, n) for n in ("STEP-RIGHT", "STEP-LEFT")]
    film = _film(skeleton, poses)
    assert check_film(inbetween(film, 9, "linear")[0]).counts()["cross"] == 1
    assert check_film(inbetween(film, 9)[0]).clean


# --- 5. the default spline ---------------------------------------------------------------------------


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**31))
def test_the_clamped_spline_never_overshoots_a_key_in_any_number(skeleton, seed):
    rng = np.random.default_rng(seed)
    a = in_limit_states(skeleton, rng, 5, spread=40)
    roots = skeleton.rest_root() + rng.uniform(-20, 20, (5, 3))
    film = key_film(skeleton, a, roots)
    out, _ = inbetween(film, 6, "spline", stage2=False)
    keys = np.flatnonzero(out.keys)
    for g in range(4):
        seg = slice(keys[g], keys[g + 1] + 1)
        lo = np.minimum(out.roots[keys[g]], out.roots[keys[g + 1]])
        hi = np.maximum(out.roots[keys[g]], out.roots[keys[g + 1]])
        assert (out.roots[seg] >= lo - 1e-9).all() and (out.roots[seg] <= hi + 1e-9).all()
        flex = skeleton.flexion
        v = out.angles[seg][:, flex]
        lo = np.minimum(v[0], v[-1])
        hi = np.maximum(v[0], v[-1])
        assert (v >= lo - 1e-9).all() and (v <= hi + 1e-9).all()


def test_the_spline_is_c1_at_the_keys(skeleton, rng):
    # velocity from either side of an inner key agrees (finite differences on a fine timing)
    a = in_limit_states(skeleton, rng, 4, spread=30)
    roots = skeleton.rest_root() + rng.uniform(-10, 10, (4, 3))
    out, _ = inbetween(key_film(skeleton, a, roots), 399, "spline", stage2=False)
    keys = np.flatnonzero(out.keys)
    posed = forward(skeleton, out.roots, out.angles).positions
    step = np.diff(posed, axis=0)  # per-frame velocity
    scale = np.abs(step).max()
    kink = np.abs(np.diff(step, axis=0)).max(axis=(1, 2))  # change of velocity per frame
    inner = np.delete(kink, keys[1:-1] - 1)
    for k in keys[1:-1]:
        # at a key the velocity changes no more than it does inside the gaps (a C0 join with a
        # tangent break would change it by a sizeable part of the velocity itself)
        assert kink[k - 1] < max(3 * inner.max(), 1e-3 * scale)


# --- the command matrix, sequences and WALK --------------------------------------------------------


def test_every_pair_of_system_commands_inbetweens_clean(skeleton, library):
    names = library.system_names()
    assert "STAND" in names and len(names) == 16
    poses = {n: _command_pose(skeleton, library, n) for n in names}
    flagged, unbalanced = [], set()
    for a in names:
        for b in names:
            out, _ = inbetween(_film(skeleton, [poses[a], poses[b]]), 10)
            r = check_film(out)
            kinds = {k for k, n in r.counts().items() if n}
            if kinds == {"balance"} and a == b:
                unbalanced.add(a)  # a held pose out of balance: the pose's own fault
            elif not r.clean:
                flagged.append((a, b, r.as_dict()))
    assert not flagged, flagged[:3]
    # held, these stand on one foot, sit on no seat or crouch behind their heels: the centre of
    # mass is outside the support, and check says so (JUMP-TAKEOFF leans its trunk 25° to stand
    # over its toes)
    assert unbalanced == {"STEP-RIGHT", "STEP-LEFT", "SIT", "CROUCH"}


def test_three_key_sequences_inbetween_clean(skeleton, library):
    names = library.system_names()
    rng = np.random.default_rng(7)
    poses = {n: _command_pose(skeleton, library, n) for n in names}
    for _ in range(25):
        seq = rng.choice(names, 3)
        out, _ = inbetween(_film(skeleton, [poses[n] for n in seq]), 8)
        r = check_film(out)
        assert r.clean, (list(seq), r.as_dict())


@pytest.mark.parametrize("mode", ["linear", "spline"])
def test_walk_films_inbetween_clean(skeleton, mode):
    from aohm.motion.walk import plan_walk, walk

    assert check_film(walk(skeleton, steps=4, mode=mode)).clean
    plan = plan_walk(skeleton, steps=4)
    out, _ = inbetween(plan.keys, [int(n) for n in plan.inbetweens])
    assert check_film(out).clean


def test_a_key_the_animator_put_under_the_floor_is_approached_without_a_jump(skeleton, library):
    # CROUCH then a stand whose body the animator kept 52 cm down (STAND itself now stands on the
    # feet; a translation of one's own still puts a key anywhere). The inbetweens go
    # down to it smoothly (not held up at the floor and dropped at the key), and the lint names
    # the key — and the inbetweens, judged against the real floor, not the key's own depth.
    crouch = _command_pose(skeleton, library, "CROUCH")
    stand = apply_command(skeleton, crouch, library.get("STAND"), library).pose
    low_stand = stand.copy()
    low_stand.root = low_stand.root + np.array([0.0, crouch.root[1] - stand.root[1], 0.0])
    out, _ = inbetween(_film(skeleton, [crouch, low_stand]), 9)
    feet = [c for c in contacts(skeleton) if c.foot]
    posed = forward(skeleton, out.roots, out.angles)
    low = np.min([posed.effectors[:, c.effector, 1] for c in feet], axis=0)
    assert low[-1] < -40.0
    assert np.abs(np.diff(out.roots[:, 1])).max() < 15.0  # no 50 cm drop at the key
    report = check_film(out)
    assert [k.number for k in report.keys] == [2] and report.keys[0].flags[0].kind == "under"
    assert report.counts()["floor"] == 1
