"""Inbetweening a capture whose body motion is on sliding hips under a still Root (the layout game
engines export). The same capture written both ways — the hips as the
ROOT, and the hips as a JOINT with six channels under a still ``Root`` — is one motion, so the
inbetweener (both stages) must give the same world positions for both."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aohm.interp import inbetween
from aohm.io.bvh import load_bvh
from aohm.kinematics.fk import forward_film

CAPTURE = Path(__file__).resolve().parents[1] / "data" / "bvh" / "mocapbank_19joints.bvh"


def under_a_still_root(text: str) -> str:
    """The capture's hierarchy put under a still ROOT 'Root' (its old ROOT becomes a JOINT
    keeping its six channels), each frame led by the Root's six zeros."""
    head, _, motion = text.partition("MOTION")
    body = head.split("HIERARCHY", 1)[1].strip()
    assert body.startswith("ROOT ")
    joint = "JOINT " + body[len("ROOT ") :]
    lines = motion.strip().splitlines()
    frames = [ln for ln in lines[2:] if ln.strip()]
    return (
        "HIERARCHY\nROOT Root\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition "
        "Zrotation Xrotation Yrotation\n"
        + joint
        + "\n}\nMOTION\n"
        + lines[0]
        + "\n"
        + lines[1]
        + "\n"
        + "\n".join("0 0 0 0 0 0 " + f for f in frames)
        + "\n"
    )


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    path = tmp_path_factory.mktemp("sliding") / "wrapped.bvh"
    path.write_text(under_a_still_root(CAPTURE.read_text()))
    return load_bvh(CAPTURE), load_bvh(path)


def _positions(film):
    p = forward_film(film)
    sk = film.skeleton
    return np.stack([p.positions[:, sk.index[n]] for n in sk.names if n != "Root"], axis=1)


def test_the_wrapped_capture_has_the_same_world_positions(both):
    plain, wrapped = both
    assert wrapped.skeleton.root == "Root" and wrapped.skeleton.translating.any()
    np.testing.assert_allclose(_positions(wrapped), _positions(plain), atol=1e-6 * plain.skeleton.height)


@pytest.mark.parametrize("mode", ["linear", "spline"])
@pytest.mark.parametrize("stage2", [False, True])
def test_inbetweens_are_the_same_motion_either_way(both, mode, stage2):
    plain, wrapped = both
    keys = np.zeros(len(plain), bool)
    keys[::6] = True
    keys[-1] = True
    a = plain.take(slice(None), keys=keys)
    b = wrapped.take(slice(None), keys=keys)
    out_a, rep_a = inbetween(a, None, mode, stage2=stage2)
    out_b, rep_b = inbetween(b, None, mode, stage2=stage2)
    assert rep_a.said == rep_b.said
    # the keys keep their shifts exactly, the inbetweens move the hips as the plain film's root
    np.testing.assert_array_equal(out_b.shifts[keys], wrapped.shifts[keys])
    np.testing.assert_allclose(_positions(out_b), _positions(out_a), atol=1e-6 * plain.skeleton.height)


def test_a_path_on_a_limb_whose_chain_slides_is_refused_in_words():
    """Paths are followed by the analytic reach, which takes offsets as fixed: a limb whose
    chain slides in the film is refused with a message, not solved wrong."""
    from aohm import DATA_DIR
    from aohm.interp import InterpolationError, JointPath
    from aohm.io.figure import build_skeleton
    from aohm.model.film import Film
    from aohm.model.pose import Pose

    text = (
        (DATA_DIR / "joint.file")
        .read_text()
        .replace(
            "joint UPPERTORSO parent WAIST\n    at        0 118 0\n    motion    spherical twist",
            "joint UPPERTORSO parent WAIST\n    at        0 118 0\n    motion    spherical twist translation",
        )
    )
    sk = build_skeleton(text, "sliding/joint.file")
    pose = Pose.initial(sk)
    film = Film(sk, np.stack([pose.root] * 2), np.stack([pose.angles] * 2))
    film.shifts[1, sk.index["UPPERTORSO"]] = [0.0, 2.0, 0.0]
    with pytest.raises(InterpolationError, match="slides"):
        inbetween(film, 3, paths={"LWRIST": JointPath("LWRIST", 1, np.zeros((0, 3)), np.zeros((2, 3)))})
