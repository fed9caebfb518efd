"""BVH import: every feature file reproduces the capture's world positions; real captures agree
with bvhio (the reference reader) frame by frame."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aohm.io.bvh import SYNTHETIC_ROOT, load_bvh, read_bvh
from aohm.io.bvh_export import save_bvh
from aohm.io.film import load_film, save_film
from aohm.io.figure_writer import figure_text
from aohm.kinematics.fk import forward, forward_film
from aohm.model.pose import limit_mask

try:  # the independent reference reader sits beside this file
    from test_bvh_reference import reference_positions
except ImportError:  # tests/io collected as a package
    from .test_bvh_reference import reference_positions

DATA = Path(__file__).parent / "data" / "bvh"
FEATURES = [
    "chain",
    "mixed_orders",
    "tabs_crlf",
    "nonroot_position",
    "two_roots",
    "zero_offsets",
    "antipode",
    "branching",
]
REAL = ["biovision_example.bvh", "mocapbank_19joints.bvh", "mixamo_55joints.bvh", "walk_23joints_xyz.bvh"]


def posed(imp):
    film = imp.film
    return forward_film(film)


def ours_by_bvh_name(imp):
    """{BVH joint name: (F, 3)} world positions and {BVH name: (F, 3)} End Site positions."""
    sk = imp.film.skeleton
    p = posed(imp)
    pos = {imp.bvh_names[n]: p.positions[:, i] for i, n in enumerate(sk.names) if n in imp.bvh_names}
    ends = {
        imp.bvh_names[e[:-4]]: p.effectors[:, k] for k, e in enumerate(sk.effector_names) if e[:-4] in imp.bvh_names
    }
    return pos, ends


#: every feature file is reproduced exactly: position channels below the root included
EXACT = FEATURES


@pytest.mark.parametrize("name", EXACT)
def test_feature_file_reproduces_world_positions_of_every_frame(name):
    imp = read_bvh(DATA / f"{name}.bvh")
    ref_pos, ref_ends = reference_positions(DATA / f"{name}.bvh")
    pos, ends = ours_by_bvh_name(imp)
    tol = 1e-9 * imp.film.skeleton.height
    assert set(pos) == set(ref_pos)
    for n in ref_pos:
        np.testing.assert_allclose(pos[n], ref_pos[n], atol=tol, rtol=0, err_msg=n)
    assert set(ends) == set(ref_ends)
    for n in ref_ends:
        np.testing.assert_allclose(ends[n], ref_ends[n], atol=tol, rtol=0, err_msg=f"End Site of {n}")
    assert imp.notes == [] or name in ("tabs_crlf", "two_roots")


@pytest.mark.parametrize("name", FEATURES)
def test_imported_joints_are_three_dof_without_limits(name):
    film = load_bvh(DATA / f"{name}.bvh")
    sk = film.skeleton
    # a joint with position channels below the root also slides (motion 'translation')
    assert all(m[:2] == ("spherical", "twist") and m[2:] in ((), ("translation",)) for m in sk.motions)
    assert sk.free.all()
    assert all(lim.theta is lim.phi is lim.psi is lim.polygon is None for lim in sk.limits)
    assert limit_mask(sk, film.angles).all()
    assert film.keys.all()
    # the initial orientation is the BVH rest pose: every rotation the identity
    np.testing.assert_allclose(sk.rest_state[:, 0], 0.0, atol=1e-9)


def test_frame_rate_comes_from_frame_time():
    assert load_bvh(DATA / "chain.bvh").fps == 30.0  # 0.033333 is 1/30 to 6 digits
    assert load_bvh(DATA / "tabs_crlf.bvh").fps == 120.0  # .0083333
    assert load_bvh(DATA / "mixed_orders.bvh").fps == 25.0  # 0.04 exactly
    assert load_bvh(DATA / "nonroot_position.bvh").fps == 10.0


def test_tabs_crlf_blank_lines_and_names_with_spaces():
    imp = read_bvh(DATA / "tabs_crlf.bvh")
    assert imp.film.skeleton.names == ("Hips", "Left_Leg")
    assert imp.bvh_names["Left_Leg"] == "Left Leg"
    assert len(imp.film) == 2
    assert any("Left Leg" in n for n in imp.notes)


def test_each_joint_uses_its_own_channel_order():
    # mixed_orders.bvh: root 'Zrotation Xposition Yrotation Yposition Xrotation Zposition', then
    # XYZ, YZX, ZYX, a two-channel and a one-channel joint — checked by the reference above; here
    # the root's interleaved position channels land in the body translation.
    film = load_bvh(DATA / "mixed_orders.bvh")
    np.testing.assert_allclose(film.roots, [[1.5, 2.5, 3.5], [0, 0, 0]])


def test_nonroot_position_channels_are_kept_as_shifts_of_the_offset():
    imp = read_bvh(DATA / "nonroot_position.bvh")
    ref_pos, _ = reference_positions(DATA / "nonroot_position.bvh")
    pos, _ = ours_by_bvh_name(imp)
    film = imp.film
    sk = film.skeleton
    # 'Fixed' has position channels constant over the frames (1 12 2): they replace its OFFSET
    np.testing.assert_allclose(sk.offsets[sk.index["Fixed"]], [1, 12, 2])
    np.testing.assert_allclose(pos["Fixed"], ref_pos["Fixed"], atol=1e-9)
    # 'Sliding' moves along its parent's Y by 0, 0, 3: its frame-1 place is the offset, the
    # rest is the film's per-frame shift, and its world positions are the file's
    np.testing.assert_allclose(sk.offsets[sk.index["Sliding"]], [0, 10, 0])
    np.testing.assert_allclose(film.shifts[:, sk.index["Sliding"]], [[0, 0, 0], [0, 0, 0], [0, 3, 0]])
    np.testing.assert_allclose(pos["Sliding"], ref_pos["Sliding"], atol=1e-9)
    assert sk.translating[sk.index["Sliding"]] and sk.translating[sk.index["Fixed"]]
    assert "translation" in sk.motions[sk.index["Sliding"]]
    assert imp.notes == []


def test_several_roots_hang_under_a_synthetic_root():
    imp = read_bvh(DATA / "two_roots.bvh")
    sk = imp.film.skeleton
    assert sk.root == SYNTHETIC_ROOT
    assert sk.parent_of("Person") == SYNTHETIC_ROOT and sk.parent_of("Ball") == SYNTHETIC_ROOT
    ref_pos, ref_ends = reference_positions(DATA / "two_roots.bvh")
    pos, ends = ours_by_bvh_name(imp)
    # the first ROOT carries the body translation; the second has no position channels and
    # stays where the file puts it while the Person moves by (5, 0, -2): it slides relative to
    # the body, so every joint is exact
    for n in ref_pos:
        np.testing.assert_allclose(pos[n], ref_pos[n], atol=1e-9, err_msg=n)
    for n in ref_ends:
        np.testing.assert_allclose(ends[n], ref_ends[n], atol=1e-9, err_msg=n)
    assert imp.film.skeleton.translating[sk.index["Ball"]]
    assert any("2 ROOTs" in n for n in imp.notes)


def test_zero_offsets_get_a_pole_along_the_parent_segment():
    sk = load_bvh(DATA / "zero_offsets.bvh").skeleton
    i = sk.index["mixamorig:LeftUpLeg"]  # zero-length End Site: continues its own offset
    np.testing.assert_allclose(sk.limit_frames[i][:, 2], [1, 0, 0], atol=1e-12)
    i = sk.index["mixamorig:HeadTop_End"]  # a leaf without End Site
    np.testing.assert_allclose(sk.limit_frames[i][:, 2], [0, 1, 0], atol=1e-12)
    i = sk.index["mixamorig:Spine"]  # zero offset, its child 40 up: the segment decides
    np.testing.assert_allclose(sk.limit_frames[i][:, 2], [0, 1, 0], atol=1e-12)
    assert sk.segment_lengths[sk.index["mixamorig:LeftUpLeg"]] == 0
    assert "mixamorig:LeftUpLeg.end" in sk.effector_names


def test_axis_child_is_the_child_with_the_longest_offset():
    sk = load_bvh(DATA / "branching.bvh").skeleton
    assert sk.names[sk.axis_child[sk.index["Hips"]]] == "Spine"  # 12 cm against 9.5 for the hips
    np.testing.assert_allclose(sk.limit_frames[0][:, 2], [0, 1, 0], atol=1e-12)


def test_antipode_of_the_pole_twist_absorbs_what_phi_cannot_carry():
    imp = read_bvh(DATA / "antipode.bvh")
    sk = imp.film.skeleton
    elbow = sk.index["Elbow"]
    th = imp.film.angles[:, elbow, 0]
    np.testing.assert_allclose(th, 180.0, atol=1e-9)  # every frame flips the forearm onto its antipode
    # frames 1 and 3 differ only by a 37° turn about the segment: φ is undefined there, so it
    # stays 0 and ψ carries it
    phi, psi = imp.film.angles[:, elbow, 1], imp.film.angles[:, elbow, 2]
    np.testing.assert_allclose(phi, 0.0, atol=1e-9)
    d = (psi[2] - psi[0] + 180) % 360 - 180
    assert abs(abs(d) - 37) < 1e-9
    ref_pos, ref_ends = reference_positions(DATA / "antipode.bvh")
    pos, ends = ours_by_bvh_name(imp)
    for n in ref_pos:
        np.testing.assert_allclose(pos[n], ref_pos[n], atol=1e-9, err_msg=n)
    np.testing.assert_allclose(ends["Finger"], ref_ends["Finger"], atol=1e-9)


def test_imported_film_saves_with_its_figure_embedded_and_reloads_bit_exact(tmp_path):
    film = load_bvh(DATA / "mixed_orders.bvh")
    out = tmp_path / "capture.film"
    save_film(film, out, embed=figure_text(film.skeleton))
    back = load_film(out)
    assert back.skeleton.names == film.skeleton.names
    np.testing.assert_array_equal(back.angles, film.angles)
    np.testing.assert_array_equal(back.roots, film.roots)
    np.testing.assert_array_equal(back.skeleton.limit_frames, film.skeleton.limit_frames)
    np.testing.assert_array_equal(back.skeleton.offsets, film.skeleton.offsets)
    assert back.fps == film.fps


def test_progress_is_reported_from_zero_to_one():
    seen = []
    load_bvh(DATA / "chain.bvh", progress=seen.append)
    assert seen[0] == 0.0 and seen[-1] == 1.0
    assert seen == sorted(seen)


def test_a_progress_callback_that_raises_cancels_the_import():
    class Cancelled(Exception):
        pass

    def cancel(fraction):
        if fraction > 0:
            raise Cancelled

    with pytest.raises(Cancelled):
        load_bvh(DATA / "chain.bvh", progress=cancel)


# --- real captures against bvhio ------------------------------------------------------------


def bvhio_positions(path):
    bvhio = pytest.importorskip("bvhio")
    root = bvhio.readAsHierarchy(str(path))
    layout = root.layout()
    frames = len(root.Keyframes)
    out = {j.Name: np.zeros((frames, 3)) for j, _, _ in layout}
    for f in range(frames):
        root.loadPose(f)
        for j, _, _ in layout:
            out[j.Name][f] = list(j.PositionWorld)
    return out, bvhio.readAsBvh(str(path))


@pytest.mark.parametrize("name", REAL)
def test_real_capture_agrees_with_bvhio_in_every_frame(bvh_dir, name):
    path = bvh_dir / name
    imp = read_bvh(path)
    ref, container = bvhio_positions(path)
    pos, _ = ours_by_bvh_name(imp)
    assert len(imp.film) == container.FrameCount == len(next(iter(ref.values())))
    assert abs(1.0 / imp.film.fps - container.FrameTime) <= 5e-7
    assert set(ref) <= set(pos)
    # bvhio computes in float32 (PyGLM vec3/quat); 1e-6 of the height is the bound
    tol = 1e-6 * imp.film.skeleton.height
    for n in ref:
        np.testing.assert_allclose(pos[n], ref[n], atol=tol, rtol=0, err_msg=n)


@pytest.mark.parametrize("name", REAL)
def test_real_capture_agrees_with_the_float64_reference(bvh_dir, name):
    imp = read_bvh(bvh_dir / name)
    ref_pos, ref_ends = reference_positions(bvh_dir / name)
    pos, ends = ours_by_bvh_name(imp)
    tol = 1e-9 * imp.film.skeleton.height
    for n in ref_pos:
        np.testing.assert_allclose(pos[n], ref_pos[n], atol=tol, rtol=0, err_msg=n)
    for n in ref_ends:
        np.testing.assert_allclose(ends[n], ref_ends[n], atol=tol, rtol=0, err_msg=n)


# --- any tree, any channel orders: a property against the float64 reference -------------------

ROT_ORDERS = [
    "Xrotation Yrotation Zrotation",
    "Xrotation Zrotation Yrotation",
    "Yrotation Xrotation Zrotation",
    "Yrotation Zrotation Xrotation",
    "Zrotation Xrotation Yrotation",
    "Zrotation Yrotation Xrotation",
    "Zrotation",
    "Xrotation Yrotation",
    "",
]


POSITIONS = ["", "Xposition ", "Yposition Zposition ", "Zposition Xposition Yposition "]


@st.composite
def captures(draw):
    """BVH text of a random capture: one or two ROOTs (the second without position channels),
    offsets (some zero), per-joint channel orders, non-root position channels that hold still
    or move every frame (both imported exactly), End Sites of any length, a few frames."""
    n = draw(st.integers(1, 7))
    second_root = draw(st.integers(1, n)) if n > 1 and draw(st.booleans()) else n
    parents = [-1] + [draw(st.integers(0, i - 1)) if i != second_root else -1 for i in range(1, n)]
    if second_root < n:  # joints after the second ROOT hang below it, in file (depth-first) order
        parents = [
            p if i <= second_root or p >= second_root else draw(st.integers(second_root, i - 1))
            for i, p in enumerate(parents)
        ]
    coord = st.sampled_from([0.0, 0.0, 1.5, -7.0, 12.25, 30.0, -0.5])
    offsets = [[draw(coord) for _ in range(3)] for _ in range(n)]
    orders = [draw(st.sampled_from(ROT_ORDERS)) for _ in range(n)]
    held = [draw(st.sampled_from(POSITIONS)) if parents[i] >= 0 else "" for i in range(n)]
    ends = [draw(st.sampled_from([None, (0.0, 0.0, 0.0), (0.0, 9.0, 2.0)])) for _ in range(n)]
    frames = draw(st.integers(1, 3))
    children = {i: [c for c in range(n) if parents[c] == i] for i in range(n)}
    value = st.floats(-180, 180, allow_nan=False).map(lambda v: round(v, 4))
    lines, columns = ["HIERARCHY"], []  # columns: None (a new value each frame) or a held value

    def block(i, depth):
        pad = " " * depth
        lines.append(f"{pad}{'ROOT' if parents[i] < 0 else 'JOINT'} J{i}")
        lines.append(pad + "{")
        lines.append(f"{pad} OFFSET {offsets[i][0]} {offsets[i][1]} {offsets[i][2]}")
        chans = ("Xposition Yposition Zposition " if i == 0 else held[i]) + orders[i]
        lines.append(f"{pad} CHANNELS {len(chans.split())} {chans}")
        # position channels hold still or take a new value every frame
        hold = draw(st.booleans())
        columns.extend(draw(coord) if c.endswith("position") and hold else None for c in chans.split())
        for c in children[i]:
            block(c, depth + 1)
        if ends[i] is not None and not children[i]:
            lines.extend(
                [f"{pad} End Site", pad + " {", f"{pad}  OFFSET {ends[i][0]} {ends[i][1]} {ends[i][2]}", pad + " }"]
            )
        lines.append(pad + "}")

    for r in [i for i in range(n) if parents[i] < 0]:
        block(r, 0)
    lines += ["MOTION", f"Frames: {frames}", "Frame Time: 0.04"]
    lines += [" ".join(str(draw(value)) if c is None else str(c) for c in columns) for _ in range(frames)]
    return "\n".join(lines) + "\n"


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(captures())
def test_any_tree_with_any_channel_orders_reproduces_the_reference(tmp_path, text):
    path = tmp_path / "random.bvh"
    path.write_text(text)
    imp = read_bvh(path)
    ref_pos, ref_ends = reference_positions(path)
    pos, ends = ours_by_bvh_name(imp)
    tol = 1e-9 * max(imp.film.skeleton.height, 1.0)
    for n in ref_pos:
        np.testing.assert_allclose(pos[n], ref_pos[n], atol=tol, rtol=0, err_msg=n)
    for n in ref_ends:
        np.testing.assert_allclose(ends[n], ref_ends[n], atol=tol, rtol=0, err_msg=n)
    # and the film survives export → import with the same world positions
    save_bvh(imp.film, tmp_path / "again.bvh")
    again = forward_film(load_bvh(tmp_path / "again.bvh")).positions
    np.testing.assert_allclose(again, posed(imp).positions, atol=1e-6 * max(imp.film.skeleton.height, 1.0), rtol=0)


def test_a_named_end_site_and_braces_on_the_name_lines(tmp_path):
    p = tmp_path / "named.bvh"
    p.write_text(
        "HIERARCHY\nROOT Hips {\n OFFSET 0 1 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
        " End Site Hips_end {\n  OFFSET 0 4 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n90 0 0\n"
    )
    film = load_bvh(p)
    assert film.fps == 2.0
    end = forward(film.skeleton, film.roots, film.angles).effectors[0, 0]
    np.testing.assert_allclose(end, [-4, 1, 0], atol=1e-12)


def test_several_roots_without_position_channels_are_exact(tmp_path):
    block = (
        "ROOT {n}\n{{\n OFFSET {x} 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n"
        " End Site\n {{\n  OFFSET 0 10 0\n }}\n}}\n"
    )
    p = tmp_path / "props.bvh"
    p.write_text(
        "HIERARCHY\n"
        + block.format(n="A", x=0)
        + block.format(n="B", x=50)
        + "MOTION\nFrames: 3\nFrame Time: 0.04\n0 0 0 0 0 0\n90 0 0 0 0 90\n0 45 0 -90 0 0\n"
    )
    imp = read_bvh(p)
    ref_pos, ref_ends = reference_positions(p)
    pos, ends = ours_by_bvh_name(imp)
    for n in ("A", "B"):
        np.testing.assert_allclose(pos[n], ref_pos[n], atol=1e-9)
        np.testing.assert_allclose(ends[n], ref_ends[n], atol=1e-9)
    assert len(imp.notes) == 1 and "2 ROOTs" in imp.notes[0]
