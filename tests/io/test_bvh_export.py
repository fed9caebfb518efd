"""BVH export: what is written reads back (with our reader, the float64 reference and bvhio)
with the world positions of every frame; the conversions it rests on are exact."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.io.bvh import load_bvh, read_bvh
from aohm.model.rotation import swing_twist_degrees
from aohm.io.bvh_export import EXPORT_ROTATION_CHANNELS, bvh_text, euler_zxy_degrees, export_message, save_bvh
from aohm.io.figure import default_skeleton
from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.rotation import axis_angle, swing_twist

try:  # the independent reference reader sits beside this file
    from test_bvh_reference import _rot, reference_positions
except ImportError:  # tests/io collected as a package
    from .test_bvh_reference import _rot, reference_positions

DATA = Path(__file__).parent / "data" / "bvh"
angle = st.floats(-180, 180, allow_nan=False)
unit = st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 0.1)


@settings(max_examples=150, deadline=None)
@given(angle, angle, angle, st.sampled_from([None, 90.0, -90.0]))
def test_euler_zxy_reproduces_any_rotation_even_at_gimbal_lock(z, x, y, lock):
    if lock is not None:
        x = lock
    r = _rot("Z", z) @ _rot("X", x) @ _rot("Y", y)  # the reference's own matrices
    a, b, c = euler_zxy_degrees(r)
    np.testing.assert_allclose(_rot("Z", a) @ _rot("X", b) @ _rot("Y", c), r, atol=1e-12)
    assert -90 - 1e-9 <= b <= 90 + 1e-9


@settings(max_examples=150, deadline=None)
@given(st.floats(0, 180), angle, angle, st.sampled_from([None, 0.0, 180.0]))
def test_swing_twist_inverse_is_exact_including_the_antipode(theta, phi, psi, pin):
    if pin is not None:
        theta = pin
    s = swing_twist(*np.radians([theta, phi, psi]))
    t, p, q = swing_twist_degrees(s)
    np.testing.assert_allclose(swing_twist(*np.radians([t, p, q])), s, atol=1e-12)
    assert abs(t - theta) < 1e-6


@settings(max_examples=60, deadline=None)
@given(unit, st.floats(170, 180))
def test_swing_twist_inverse_near_the_antipode(axis, deg):
    s = axis_angle(np.array(axis), np.radians(deg))
    np.testing.assert_allclose(swing_twist(*np.radians(swing_twist_degrees(s))), s, atol=1e-12)


def random_film(skeleton, frames=12, seed=3, spread=60.0):
    rng = np.random.default_rng(seed)
    angles = skeleton.rest_state + rng.uniform(-spread, spread, (frames, len(skeleton), 3))
    angles[..., 0] = np.clip(angles[..., 0], 0, 180)
    roots = skeleton.rest_root() + rng.uniform(-50, 50, (frames, 3))
    keys = rng.random(frames) < 0.5
    return Film(skeleton, roots, angles, keys, fps=24)


def world(film):
    p = forward(film.skeleton, film.roots, film.angles)
    return p.positions, p.effectors


def same_effectors(first, second, tol):
    """Effectors of ``first`` are in ``second`` at the same places (a leaf without a tip is
    written with a zero-length End Site, so ``second`` may have more)."""
    e1, e2 = world(first)[1], world(second)[1]
    names2 = second.skeleton.effector_names
    for k, n in enumerate(first.skeleton.effector_names):
        np.testing.assert_allclose(e2[:, names2.index(n)], e1[:, k], atol=tol, rtol=0, err_msg=n)


def test_default_figure_film_exports_and_reimports_with_the_same_world_positions(tmp_path):
    film = random_film(default_skeleton())
    out = tmp_path / "walk.bvh"
    save_bvh(film, out)
    back = load_bvh(out)
    assert back.skeleton.names == film.skeleton.names
    assert len(back) == len(film) and back.fps == 24
    pos, eff = world(film)
    bpos, beff = world(back)
    tol = 1e-6 * film.skeleton.height
    np.testing.assert_allclose(bpos, pos, atol=tol, rtol=0)
    np.testing.assert_allclose(beff, eff, atol=tol, rtol=0)  # tips come back as End Sites


def test_exported_file_read_by_the_reference_and_by_bvhio(tmp_path):
    bvhio = pytest.importorskip("bvhio")
    film = random_film(default_skeleton(), frames=5)
    out = tmp_path / "f.bvh"
    save_bvh(film, out)
    pos, _ = world(film)
    ref, _ = reference_positions(out)
    tol = 1e-6 * film.skeleton.height
    for i, n in enumerate(film.skeleton.names):
        np.testing.assert_allclose(ref[n], pos[:, i], atol=tol, rtol=0, err_msg=n)
    root = bvhio.readAsHierarchy(str(out))
    layout = root.layout()
    for f in range(len(film)):
        root.loadPose(f)
        for j, _, _ in layout:
            np.testing.assert_allclose(list(j.PositionWorld), pos[f, film.skeleton.index[j.Name]], atol=tol, rtol=0)


def test_written_conventions_y_up_channels_and_root_offset(tmp_path):
    text = bvh_text(random_film(default_skeleton(), frames=2))
    lines = [ln.strip() for ln in text.splitlines()]
    assert lines[0] == "HIERARCHY" and lines[1] == "ROOT WAIST"
    assert lines[3] == "OFFSET 0.000000 0.000000 0.000000"
    assert lines[4] == "CHANNELS 6 Xposition Yposition Zposition " + " ".join(EXPORT_ROTATION_CHANNELS)
    assert "CHANNELS 3 Zrotation Xrotation Yrotation" in lines
    assert "Frames: 2" in lines and "Frame Time: 0.041666666666666664" in lines
    # the neck is 7 cm above the throat: Y up, centimetres
    i = lines.index("JOINT NECK")
    assert lines[i + 2] == "OFFSET 0.000000 7.000000 0.000000"


def test_dropped_parts_are_named_for_the_default_figure_not_for_a_capture(tmp_path):
    film = random_film(default_skeleton(), frames=3)
    dropped = save_bvh(film, tmp_path / "a.bvh")
    assert any("joint limits" in d for d in dropped)
    assert any("motion types" in d for d in dropped)
    assert any("key-frame marks" in d for d in dropped)
    msg = export_message(tmp_path / "a.bvh", film, dropped)
    assert "Y up" in msg and "centimetres" in msg and "Zrotation Xrotation Yrotation" in msg
    assert "joint limits" in msg
    capture = load_bvh(DATA / "chain.bvh")
    assert save_bvh(capture, tmp_path / "b.bvh") == []


@pytest.mark.parametrize("name", ["chain", "mixed_orders", "tabs_crlf", "zero_offsets", "antipode", "branching"])
def test_import_export_import_reproduces_every_frame(tmp_path, name):
    first = load_bvh(DATA / f"{name}.bvh")
    save_bvh(first, tmp_path / "again.bvh")
    second = load_bvh(tmp_path / "again.bvh")
    assert second.skeleton.names == first.skeleton.names
    p1, p2 = world(first)[0], world(second)[0]
    tol = 1e-6 * first.skeleton.height
    np.testing.assert_allclose(p2, p1, atol=tol, rtol=0)
    same_effectors(first, second, tol)


@pytest.mark.parametrize(
    "name", ["biovision_example.bvh", "mocapbank_19joints.bvh", "mixamo_55joints.bvh", "walk_23joints_xyz.bvh"]
)
def test_real_capture_import_export_import(bvh_dir, tmp_path, name):
    first = read_bvh(bvh_dir / name).film
    save_bvh(first, tmp_path / name)
    second = load_bvh(tmp_path / name)
    assert len(second) == len(first) and second.fps == first.fps
    p1, p2 = world(first)[0], world(second)[0]
    tol = 1e-6 * first.skeleton.height
    np.testing.assert_allclose(p2, p1, atol=tol, rtol=0)
    same_effectors(first, second, tol)


def test_a_failed_export_leaves_the_old_file(tmp_path):
    out = tmp_path / "keep.bvh"
    out.write_text("old")

    def fail(fraction):
        if fraction > 0.5:
            raise RuntimeError("cancelled")

    with pytest.raises(RuntimeError):
        save_bvh(random_film(default_skeleton(), frames=2), out, progress=fail)
    assert out.read_text() == "old"


def test_export_progress_runs_from_zero_to_one(tmp_path):
    seen = []
    save_bvh(random_film(default_skeleton(), frames=2), tmp_path / "p.bvh", progress=seen.append)
    assert seen[0] == 0.0 and seen[-1] == 1.0 and seen == sorted(seen)


def test_an_empty_film_exports_as_zero_frames(tmp_path):
    sk = default_skeleton()
    film = Film(sk, np.zeros((0, 3)), np.zeros((0, len(sk), 3)))
    save_bvh(film, tmp_path / "e.bvh")
    assert len(load_bvh(tmp_path / "e.bvh")) == 0


@pytest.mark.parametrize("source", ["default", "two_roots", "zero_offsets"])
def test_layout_is_what_blenders_line_based_importer_expects(source, tmp_path):
    """Blender's io_anim_bvh reads by line: after 'ROOT/JOINT name' it skips the '{' line and
    takes OFFSET from the next and CHANNELS from the one after; 'End Site' likewise; 'Frames:'
    must be two words, 'Frame Time:' three; a rotating joint must list all three rotations
    (it reads all three); the root location is 'channels − OFFSET', so OFFSET must be 0."""
    film = random_film(default_skeleton(), frames=3) if source == "default" else load_bvh(DATA / f"{source}.bvh")
    lines = [ln.split() for ln in bvh_text(film).splitlines() if ln.strip()]
    for i, w in enumerate(lines):
        if w[0] in ("ROOT", "JOINT"):
            assert len(w) == 2 and lines[i + 1] == ["{"]
            assert lines[i + 2][0] == "OFFSET" and len(lines[i + 2]) == 4
            assert lines[i + 3][0] == "CHANNELS" and int(lines[i + 3][1]) == len(lines[i + 3]) - 2
            assert sorted(c for c in lines[i + 3][2:] if c.endswith("rotation")) == [
                "Xrotation",
                "Yrotation",
                "Zrotation",
            ]
            if w[0] == "ROOT":
                assert [float(x) for x in lines[i + 2][1:]] == [0, 0, 0]
        if w[0] == "End":
            assert w == ["End", "Site"] and lines[i + 1] == ["{"] and lines[i + 2][0] == "OFFSET"
            assert lines[i + 3] == ["}"]
    m = lines.index(["MOTION"])
    assert lines[m + 1] == ["Frames:", str(len(film))] and lines[m + 2][:2] == ["Frame", "Time:"]
    assert len(lines[m + 2]) == 3 and len(lines) == m + 3 + len(film)
    assert sum(w[0] == "ROOT" for w in lines) == 1
