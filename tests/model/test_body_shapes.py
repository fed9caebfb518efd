"""Boxes for figures from captures: sizes follow the bone lengths in the
default figure's proportions, the parts found by structure, not by names."""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest

from aohm.io.bvh import load_bvh
from aohm.model.body_shapes import body_parts, body_shapes
from aohm.model.skeleton import Skeleton

CAPTURES = ("walk_23joints_xyz.bvh", "mocapbank_19joints.bvh", "mixamo_55joints.bvh", "biovision_example.bvh")
LEG = re.compile(r"(UpLeg|Leg|Hip|Knee|Ankle|Foot|Toe)", re.I)
ARM = re.compile(r"(Collar|Shoulder|Arm|Elbow|Wrist|Hand)", re.I)


def test_the_default_figure_gets_back_its_own_seg_file(skeleton):
    # the proportions are read off data/seg.file: applied to its own figure they give it back
    np.testing.assert_allclose(body_shapes(skeleton), skeleton.segment_shapes, atol=0.1)


@pytest.mark.parametrize("name", CAPTURES)
def test_arms_legs_trunk_and_head_of_real_captures(bvh_dir, name):
    sk = load_bvh(bvh_dir / name).skeleton
    parts = dict(zip(sk.names, body_parts(sk)))
    for joint, part in parts.items():
        base = joint.split(":")[-1]
        if "Hand" in base and part == "digit":
            continue  # thumbs and fingers off the main chain
        if LEG.search(base) and not base.startswith("Hips"):
            assert part in ("thigh", "shin", "foot"), (joint, part)
        elif ARM.search(base):
            assert part in ("clavicle", "upper arm", "forearm", "hand"), (joint, part)
    assert parts[sk.root] == "waist" and "head" in parts.values()


@pytest.mark.parametrize("name", CAPTURES)
def test_names_play_no_part_and_boxes_scale_with_the_figure(bvh_dir, name):
    sk = load_bvh(bvh_dir / name).skeleton
    renamed = {n: f"J{i}" for i, n in enumerate(sk.names)}
    specs = [
        replace(s, name=renamed[s.name], parent=renamed.get(s.parent), axis_child=renamed.get(s.axis_child))
        for s in sk.specs
    ]
    anon = Skeleton(specs)
    assert body_parts(anon) == [body_parts(sk)[sk.index[n]] for n in renamed]
    big = Skeleton(
        [
            replace(
                s, position=tuple(3 * np.array(s.position)), tip=None if s.tip is None else tuple(3 * np.array(s.tip))
            )
            for s in sk.specs
        ]
    )
    np.testing.assert_allclose(body_shapes(big), 3 * body_shapes(sk), rtol=1e-9)


def test_imported_limbs_are_about_a_third_as_thick_as_long(bvh_dir):
    sk = load_bvh(bvh_dir / "mocapbank_19joints.bvh").skeleton
    for joint in ("LeftShoulder", "LeftElbow", "LeftHip", "RightKnee"):
        j = sk.index[joint]
        assert 0.2 <= sk.segment_shapes[j, 0] / sk.segment_lengths[j] <= 0.4
    # the trunk is a body's width, not a stick: wider than the thigh is thick
    assert sk.segment_shapes[sk.index["Hips"], 0] > 1.5 * sk.segment_shapes[sk.index["LeftHip"], 0]


def test_a_still_root_above_sliding_hips_is_a_thin_rod_and_the_body_is_sorted_below_it():
    from pathlib import Path

    from aohm.model.body_shapes import THINNEST

    sk = load_bvh(Path(__file__).parents[1] / "io" / "data" / "bvh" / "hips_below_still_root.bvh").skeleton
    parts = dict(zip(sk.names, body_parts(sk)))
    assert parts["Root"] == "holder" and parts["Hips"] != "holder"
    np.testing.assert_allclose(body_shapes(sk)[sk.index["Root"]], THINNEST * sk.height)


def test_wrapping_a_capture_under_a_still_root_keeps_its_body_parts(tmp_path):
    import importlib.util
    from pathlib import Path

    capture = Path(__file__).resolve().parents[1] / "data" / "bvh" / "mocapbank_19joints.bvh"
    spec = importlib.util.spec_from_file_location(
        "sliding", Path(__file__).parents[1] / "interp" / "test_sliding_inbetween.py"
    )
    sliding = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(sliding)
    (tmp_path / "wrapped.bvh").write_text(sliding.under_a_still_root(capture.read_text()))
    wrapped = load_bvh(tmp_path / "wrapped.bvh").skeleton
    assert body_parts(wrapped) == ["holder"] + body_parts(load_bvh(capture).skeleton)


def test_a_figure_of_no_height_gets_boxes_its_seg_file_reader_takes_back(tmp_path):
    """Found by the round trip of every accepted input: a one-joint capture (height 0) got boxes 0 cm wide, which
    the film's embedded seg.file then refused on reopening."""
    from aohm.io.bvh import read_bvh
    from aohm.io.film import load_film, save_film

    src = tmp_path / "one.bvh"
    src.write_text(
        "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 3 Zrotation Xrotation Yrotation\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.04\n0 0 0\n"
    )
    film = read_bvh(src).film
    assert (film.skeleton.segment_shapes > 0).all()
    save_film(film, tmp_path / "one.film")
    assert len(load_film(tmp_path / "one.film")) == 1
