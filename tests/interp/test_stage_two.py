"""Stage 2 (thesis section 3.2.2 and beyond): one held contact by translating the body, eq. 6,
several held by limb reach, an ankle at its limit turning the foot about its contact."""

from __future__ import annotations

import numpy as np

from aohm.interp import inbetween
from aohm.kinematics.fk import forward
from aohm.kinematics.reach import reach_batch
from aohm.model.pose import limit_mask
from aohm.model.rotation import polar_angles

from .helpers import key_film


def _effector(skeleton, film, name):
    e = skeleton.effector_names.index(name)
    return forward(skeleton, film.roots, film.angles).effectors[:, e]


def _only_left_foot_still(skeleton):
    """Key 2 turns the trunk and moves the arms, head and right leg; the root is then shifted
    so that the left foot's end (LANKLE.end) is exactly where it was in key 1."""
    idx = skeleton.index
    a = np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)).copy()
    a[1, idx["WAIST"]] = [12.0, 30.0, 15.0]
    a[1, idx["LSHOULDER"], 2] = 30.0
    a[1, idx["RELBOW"], 0] = 60.0
    a[1, idx["NECK"], 0] = 20.0
    a[1, idx["RKNEE"], 0] = 40.0
    film = key_film(skeleton, a)
    e = skeleton.effector_names.index("LANKLE.end")
    eff = forward(skeleton, film.roots, film.angles).effectors[:, e]
    film.roots[1] += eff[0] - eff[1]
    return film


def test_only_the_left_foot_unchanged_keeps_it_within_a_micrometre(skeleton):
    film = _only_left_foot_still(skeleton)
    moved = np.linalg.norm(
        forward(skeleton, film.roots, film.angles).effectors[1]
        - forward(skeleton, film.roots, film.angles).effectors[0],
        axis=-1,
    )
    assert list(np.array(skeleton.effector_names)[moved < 1e-9]) == ["LANKLE.end"]
    out, report = inbetween(film, 9)
    assert report.planted == [("left foot",)] and report.rules == ["contacts"]
    assert report.said == ["left foot held"]
    foot = _effector(skeleton, out, "LANKLE.end")
    assert np.abs(foot - foot[0]).max() < 1e-6
    # without stage 2 the trunk's turn swings the foot through the air: the heuristic did work
    loose, _ = inbetween(film, 9, stage2=False)
    assert np.abs(_effector(skeleton, loose, "LANKLE.end") - foot[0]).max() > 0.5


def test_a_root_moved_100_cm_moves_100_over_n_plus_1_per_frame(skeleton):
    a = np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)).copy()
    a[1, skeleton.index["LELBOW"], 0] = 45.0  # no effector stays put
    roots = np.stack([skeleton.rest_root(), skeleton.rest_root() + [0.0, 0.0, 100.0]])
    film = key_film(skeleton, a, roots)
    for n in (1, 4, 9):
        out, report = inbetween(film, n)
        assert report.rules == ["grounded"] and report.planted == [()]
        np.testing.assert_allclose(np.diff(out.roots[:, 2]), 100.0 / (n + 1), atol=1e-12)
        np.testing.assert_allclose(out.roots[:, :2], roots[:1, :2].repeat(n + 2, 0), atol=1e-12)


def _crouch(skeleton, drop=3.0, forward_cm=0.0, check_limits=True):
    """Key 2: the body lowered ``drop`` cm and moved forward, both legs re-solved by reach so that
    each ankle is where it was, each foot turned back to its planted toe."""
    rest = np.broadcast_to(skeleton.rest_state, (1, len(skeleton), 3)).copy()
    for side in "LR":  # a relaxed stance, knees soft
        rest[0, skeleton.index[side + "KNEE"], 0] = 20.0
        rest[0, skeleton.index[side + "ANKLE"], 0] = 10.0
    root1 = skeleton.rest_root()
    root2 = root1 + [0.0, -drop, forward_cm]
    posed = forward(skeleton, root1, rest[0])
    angles = rest.copy()
    for ankle in ("LANKLE", "RANKLE"):
        j = skeleton.index[ankle]
        angles, ok, _ = reach_batch(skeleton, root2[None], angles, ankle, posed.positions[j][None])
        assert ok.all()
        e = skeleton.effector_names.index(f"{ankle}.end")
        p2 = forward(skeleton, root2, angles[0])
        wp = p2.rotations[skeleton.parents[j]]
        want = posed.effectors[e] - p2.positions[j]
        local = skeleton.limit_frames[j].T @ wp.T @ (want / np.linalg.norm(want))
        t, p = polar_angles(local)
        angles[0, j, :2] = np.degrees([t, p])
    film = key_film(skeleton, np.concatenate([rest, angles]), np.stack([root1, root2]))
    feet = forward(skeleton, film.roots, film.angles).effectors[
        :, [skeleton.effector_names.index(n) for n in ("LANKLE.end", "RANKLE.end")]
    ]
    assert np.abs(feet[1] - feet[0]).max() < 1e-9  # both feet planted in both keys
    if check_limits:
        assert limit_mask(skeleton, film.angles).all()
    return film, feet[0]


def test_both_feet_planted_are_kept_by_leg_reach_and_the_slide_is_reported(skeleton):
    film, planted = _crouch(skeleton)
    out, report = inbetween(film, 9)
    assert report.rules == ["contacts"] and report.said == ["both feet held"]
    assert report.planted == [("left foot", "right foot")]
    posed = forward(skeleton, out.roots, out.angles)
    ends = posed.effectors[:, [skeleton.effector_names.index(n) for n in ("LANKLE.end", "RANKLE.end")]]
    slide = np.linalg.norm(ends - planted, axis=-1).max()
    assert slide < 1e-6
    assert abs(report.foot_slide_cm[0] - slide) < 1e-9
    # the body follows eq. 6 and the thesis's single translation could not have held both feet
    np.testing.assert_allclose(
        np.diff(out.roots, axis=0), np.tile((film.roots[1] - film.roots[0]) / 10, (10, 1)), atol=1e-12
    )
    loose, _ = inbetween(film, 9, stage2=False)
    ends_loose = forward(skeleton, loose.roots, loose.angles).effectors[:, [3, 4]]
    assert np.linalg.norm(ends_loose - planted, axis=-1).max() > 0.1


def test_nothing_planted_and_root_still_leaves_stage_1_alone(skeleton):
    a = np.broadcast_to(skeleton.rest_state, (2, len(skeleton), 3)).copy()
    for name in ("LELBOW", "RELBOW", "LKNEE", "RKNEE", "NECK"):
        a[1, skeleton.index[name], 0] = 30.0
    film = key_film(skeleton, a)
    out, report = inbetween(film, 5, floor=None)
    plain, _ = inbetween(film, 5, stage2=False)
    assert report.rules == ["still"]
    np.testing.assert_array_equal(out.roots, plain.roots)
    np.testing.assert_array_equal(out.angles, plain.angles)


def test_a_foot_whose_ankle_cannot_bend_further_turns_about_its_toe(skeleton):
    # a deep crouch with flat feet needs more dorsiflexion than the ankle's 20°: the second key
    # breaks the limit; in the inbetweens the ankle stops at its limit and the heel comes up
    # instead, the toe staying on its contact (the foot turns about it)
    film, planted = _crouch(skeleton, 8.0, 3.0, check_limits=False)
    out, report = inbetween(film, 9)
    inb = ~out.keys
    assert limit_mask(skeleton, out.angles[inb]).all()
    posed = forward(skeleton, out.roots, out.angles)
    ends = posed.effectors[:, [3, 4]]
    slide = np.linalg.norm(ends - planted, axis=-1)[inb].max()
    assert slide < 1e-3
    assert abs(report.max_foot_slide_cm - slide) < 1e-9
    assert {"LANKLE", "RANKLE"} <= {j for _, j in report.held_at_limit}
    flat = forward(skeleton, film.roots, film.angles).positions[0, skeleton.index["LANKLE"], 1]
    assert posed.positions[inb, skeleton.index["LANKLE"], 1].max() > flat + 0.1  # the heel rose
