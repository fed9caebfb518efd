"""Mirroring a body held by a still Root (the game-engine layout, hips sliding below
a ``Root``): the body is mirrored through its own plane, the Root stays as it is."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.cli import main
from aohm.io.bvh import load_bvh
from aohm.io.registry import load_any
from aohm.kinematics.fk import forward
from aohm.model.mirror import mirror_motion, mirror_pose, symmetry_of
from aohm.model.pose import Pose

M = np.array([-1.0, 1.0, 1.0])
CAPTURES = Path(__file__).resolve().parents[1] / "data" / "bvh"


def held_capture(dx: float, frames: list[list[float]]) -> str:
    """Root at the origin holding hips at x = dx (the body's plane), two mirror-image legs with
    knees; every joint but the knees has six channels. Frame 1 is the symmetric rest."""
    six = "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
    three = "CHANNELS 3 Zrotation Xrotation Yrotation"

    def leg(side, x):
        return (
            f"JOINT {side}UpLeg\n{{\n OFFSET {x} 0 0\n {six}\n JOINT {side}Leg\n {{\n  OFFSET 0 -42 3\n"
            f"  {three}\n  End Site\n  {{\n   OFFSET 0 -40 -2\n  }}\n }}\n}}\n"
        )

    rest = [0, 0, 0, 0, 0, 0, dx, 90, 0, 0, 0, 0, 11, 0, 1, 0, 0, 0, 0, 0, 0, -11, 0, 1, 0, 0, 0, 0, 0, 0]
    lines = [" ".join(f"{v:.6f}" for v in row) for row in [rest, *frames]]
    return (
        "HIERARCHY\nROOT Root\n{\n OFFSET 0 0 0\n "
        + six
        + "\n JOINT Hips\n {\n  OFFSET 0 0 0\n  "
        + six
        + "\n"
        + leg("Left", 11)
        + leg("Right", -11)
        + " }\n}\nMOTION\n"
        f"Frames: {len(lines)}\nFrame Time: 0.04\n" + "\n".join(lines) + "\n"
    )


angle = st.floats(-60, 60)
move = st.floats(-30, 30)
frame = st.tuples(
    *(
        [move] * 3
        + [angle] * 3
        + [move] * 3
        + [angle] * 3
        + [st.floats(-3, 3)] * 3
        + [angle] * 3
        + [angle] * 3
        + [st.floats(-3, 3)] * 3
        + [angle] * 3
        + [angle] * 3
    )
).map(list)


def world(sk, roots, angles, shifts):
    p = forward(sk, roots, angles, shifts)
    return p.positions, p.effectors


@settings(max_examples=40, deadline=None)
@given(dx=st.floats(-60, 60), frames=st.lists(frame, min_size=1, max_size=3))
def test_the_body_is_the_reflection_through_its_own_plane_and_the_root_stays(tmp_path_factory, dx, frames):
    dx = float(f"{dx:.6f}")  # as the file writes it
    path = tmp_path_factory.mktemp("held") / "held.bvh"
    path.write_text(held_capture(dx, frames))
    film = load_bvh(path)
    sk = film.skeleton
    sym = symmetry_of(sk)
    assert sk.names[sym.hub] == "Hips" and sym.held[sk.index["Root"]] and sym.plane_x == pytest.approx(dx)
    roots, angles, shifts = mirror_motion(sk, film.roots, film.angles, film.shifts)
    root = sk.index["Root"]
    assert np.array_equal(roots, film.roots) and np.array_equal(angles[:, root], film.angles[:, root])
    pos, ends = world(sk, film.roots, film.angles, film.shifts)
    mpos, mends = world(sk, roots, angles, shifts)
    c = np.array([dx, 0.0, 0.0])
    body = [j for j in range(len(sk)) if j != root]
    np.testing.assert_allclose(mpos[:, sym.partner[body]], (pos[:, body] - c) * M + c, atol=1e-9)
    np.testing.assert_allclose(mends[:, sym.effector_partner], (ends - c) * M + c, atol=1e-9)
    # twice is the pose again, in the world
    back = mirror_motion(sk, roots, angles, shifts)
    np.testing.assert_allclose(world(sk, *back)[0], pos, atol=1e-9)


def test_one_side_onto_the_other_leaves_the_root_and_the_hips(tmp_path):
    path = tmp_path / "held.bvh"
    path.write_text(
        held_capture(
            -25.0,
            [[3, 1, 2, 10, 5, -5, -20, 91, 4, 10, 20, 30, 1, 0.5, 0, 20, -10, 5, 30, 0, 0, 0, 0, 0, 0, 0, 0, 5, 5, 5]],
        )
    )
    film = load_bvh(path)
    sk = film.skeleton
    pose = film.load_frame(2)
    out = mirror_pose(sk, pose, "left")
    hips, root = sk.index["Hips"], sk.index["Root"]
    assert np.array_equal(out.root, pose.root)
    assert np.array_equal(out.angles[[root, hips]], pose.angles[[root, hips]])
    assert np.array_equal(out.shifts[[root, hips]], pose.shifts[[root, hips]])
    right = [sk.index[n] for n in ("RightUpLeg", "RightLeg")]
    left = [sk.index[n] for n in ("LeftUpLeg", "LeftLeg")]
    assert not np.allclose(out.angles[right], pose.angles[right])
    assert np.array_equal(out.angles[left], pose.angles[left])


@pytest.fixture
def wrapped(tmp_path):
    capture = CAPTURES / "mocapbank_19joints.bvh"
    try:
        from tests.interp.test_sliding_inbetween import under_a_still_root
    except ImportError:
        import sys

        sys.path.insert(0, str(Path(__file__).parents[1] / "interp"))
        from test_sliding_inbetween import under_a_still_root
    path = tmp_path / "wrapped.bvh"
    path.write_text(under_a_still_root(capture.read_text()))
    return capture, path


def test_a_real_capture_under_a_still_root_mirrors_as_the_capture_itself(wrapped):
    plain_path, held_path = wrapped
    plain, held = load_bvh(plain_path), load_bvh(held_path)
    ps, hs = plain.skeleton, held.skeleton
    pr, pa, _ = mirror_motion(ps, plain.roots, plain.angles)
    hr, ha, hsh = mirror_motion(hs, held.roots, held.angles, held.shifts)
    a = forward(ps, pr, pa).positions
    b = forward(hs, hr, ha, hsh).positions
    names = ps.names
    np.testing.assert_allclose(b[:, [hs.index[n] for n in names]], a, atol=1e-9 * ps.height)


def test_aohm_mirror_writes_the_mirrored_held_capture(wrapped, tmp_path, capsys):
    _, held_path = wrapped
    out = tmp_path / "mirrored.film"
    assert main(["mirror", str(held_path), "-o", str(out)]) == 0
    assert "left/right pairs" in capsys.readouterr().out
    film, mirrored = load_bvh(held_path), load_any(out)
    assert np.array_equal(mirrored.roots, film.roots)
    assert not np.allclose(mirrored.shifts, film.shifts)


def test_a_pose_of_a_held_body_without_shifts_mirrors_as_one_with_zero_shifts(tmp_path):
    path = tmp_path / "held.bvh"
    path.write_text(held_capture(-25.0, []))
    sk = load_bvh(path).skeleton
    pose = Pose.initial(sk)
    pose.angles[sk.index["LeftUpLeg"]] = [20.0, 30.0, 10.0]
    assert pose.shifts is None
    out = mirror_pose(sk, pose)
    zero = mirror_pose(sk, Pose(pose.root, pose.angles, np.zeros((len(sk), 3))))
    assert out == zero and out.shifts is not None
