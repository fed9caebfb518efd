"""Position channels below the root: every channel kept.

Two layouts written for these tests — the body's motion on hips under a still ``Root`` (game
engine exports), and six channels on every joint — are imported, checked frame by frame against
the independent reference reader (tests/io/test_bvh_reference.py) and bvhio, exported, read
back, and carried through a .film file and a change of units.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aohm.cli import main
from aohm.io.bvh import load_bvh, read_bvh
from aohm.io.bvh_export import bvh_text, save_bvh
from aohm.io.film import load_film, save_film
from aohm.io.units import scaled_film
from aohm.kinematics.fk import forward_film

try:
    from test_bvh_reference import reference_positions
except ImportError:  # tests/io collected as a package
    from .test_bvh_reference import reference_positions

DATA = Path(__file__).parent / "data" / "bvh"
LAYOUTS = ["hips_below_still_root", "six_channels_everywhere", "nonroot_position", "two_roots"]


def world(film):
    """{our joint name: (F, 3)} and {effector name: (F, 3)} world positions, shifts included."""
    p = forward_film(film)
    sk = film.skeleton
    return (
        {n: p.positions[:, i] for i, n in enumerate(sk.names)},
        {n: p.effectors[:, k] for k, n in enumerate(sk.effector_names)},
    )


@pytest.mark.parametrize("name", LAYOUTS)
def test_world_positions_of_every_joint_and_frame_equal_the_reference(name):
    imp = read_bvh(DATA / f"{name}.bvh")
    ref, ref_ends = reference_positions(DATA / f"{name}.bvh")
    ours, ends = world(imp.film)
    tol = 1e-6 * imp.film.skeleton.height
    for bvh_name, want in ref.items():
        mine = [n for n, b in imp.bvh_names.items() if b == bvh_name][0]
        np.testing.assert_allclose(ours[mine], want, atol=tol, rtol=0, err_msg=bvh_name)
    for bvh_name, want in ref_ends.items():
        mine = [n for n, b in imp.bvh_names.items() if b == bvh_name][0]
        np.testing.assert_allclose(ends[f"{mine}.end"], want, atol=tol, rtol=0, err_msg=bvh_name)


def test_the_hips_carry_the_body_motion_under_a_still_root():
    film = load_bvh(DATA / "hips_below_still_root.bvh")
    sk = film.skeleton
    hips = sk.index["Hips"]
    assert sk.translating[hips] and not sk.translating[sk.index["LeftUpLeg"]]
    np.testing.assert_allclose(film.roots, 0.0)  # the Root holds still
    # the hips move by the channels' change from frame 1 (10, 2, -6) per frame
    np.testing.assert_allclose(film.shifts[:, hips], [[0, 0, 0], [10, 2, -6], [20, 4, -12]])
    np.testing.assert_allclose(
        forward_film(film).positions[:, hips], [[1, 91, 2], [11, 93, -4], [21, 95, -10]], atol=1e-9
    )


@pytest.mark.parametrize("name", LAYOUTS)
def test_export_writes_the_channels_back_and_reads_back_the_same(tmp_path, name):
    film = load_bvh(DATA / f"{name}.bvh")
    save_bvh(film, tmp_path / "out.bvh")
    back = load_bvh(tmp_path / "out.bvh")
    assert back.skeleton.names == film.skeleton.names
    np.testing.assert_array_equal(back.skeleton.translating, film.skeleton.translating)
    np.testing.assert_allclose(
        forward_film(back).positions, forward_film(film).positions, atol=1e-5 * film.skeleton.height, rtol=0
    )
    # and the reference reader agrees with the exported file
    ref, _ = reference_positions(tmp_path / "out.bvh")
    mine, _ = world(film)
    for n, want in ref.items():
        np.testing.assert_allclose(mine[n], want, atol=1e-5 * film.skeleton.height, rtol=0, err_msg=n)


def test_exported_hierarchy_gives_sliding_joints_position_channels():
    film = load_bvh(DATA / "hips_below_still_root.bvh")
    text = bvh_text(film)
    lines = [ln.strip() for ln in text.splitlines()]
    hips = lines.index("JOINT Hips")
    assert lines[hips + 3].startswith("CHANNELS 6 Xposition Yposition Zposition")
    leg = lines.index("JOINT LeftUpLeg")
    assert lines[leg + 3] == "CHANNELS 3 Zrotation Xrotation Yrotation"


@pytest.mark.parametrize("name", LAYOUTS)
def test_film_file_round_trips_the_shifts_exactly(tmp_path, name):
    film = load_bvh(DATA / f"{name}.bvh")
    save_film(film, tmp_path / "c.film")
    text = (tmp_path / "c.film").read_text()
    assert text.startswith("AOHM-FILM 3\n")
    back = load_film(tmp_path / "c.film")
    np.testing.assert_array_equal(back.shifts, film.shifts)
    np.testing.assert_array_equal(back.angles, film.angles)
    np.testing.assert_array_equal(back.roots, film.roots)


def test_units_scale_the_shifts_with_the_figure():
    film = load_bvh(DATA / "six_channels_everywhere.bvh")
    inches = scaled_film(film, 2.54)
    np.testing.assert_allclose(forward_film(inches).positions, 2.54 * forward_film(film).positions, atol=1e-9)


def test_convert_in_inches_keeps_every_channel(tmp_path):
    out = tmp_path / "c.film"
    assert main(["convert", str(DATA / "hips_below_still_root.bvh"), str(out), "--units", "in"]) == 0
    film = load_film(out)
    ref, _ = reference_positions(DATA / "hips_below_still_root.bvh")
    np.testing.assert_allclose(
        forward_film(film).positions[:, film.skeleton.index["Hips"]],
        2.54 * ref["Hips"],
        atol=1e-6 * film.skeleton.height,
    )


def test_bvhio_reads_the_same_world_positions():
    bvhio = pytest.importorskip("bvhio", reason="bvhio (the reference BVH library) is not installed")
    for name in ("hips_below_still_root", "six_channels_everywhere"):
        path = DATA / f"{name}.bvh"
        film = load_bvh(path)
        ours, _ = world(film)
        root = bvhio.readAsHierarchy(str(path))
        for f in range(len(film)):
            root.loadPose(f)
            for joint, _, _ in root.layout():
                got = np.array(list(joint.PositionWorld), float)
                # bvhio computes in float32
                np.testing.assert_allclose(ours[joint.Name][f], got, atol=1e-4, err_msg=f"{name} {joint.Name}")
