"""The fidelity bench's yardstick: its own composition agrees with forward kinematics, and its
slerp baseline passes through the keys."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.bench import fidelity
from aohm.kinematics.fk import forward, local_rotations


def test_the_independent_composition_and_the_baseline(bvh_dir):
    pytest.importorskip("scipy")
    from aohm.io.bvh import load_bvh

    film = load_bvh(bvh_dir / "mocapbank_19joints.bvh")
    sk = film.skeleton
    part = film.frames(range(1, 62))
    truth = forward(sk, part.roots, part.angles).positions
    mine = fidelity.compose(sk, part.roots, local_rotations(sk, part.angles))
    np.testing.assert_allclose(mine, truth, atol=1e-9)
    base = fidelity.baseline(sk, part, 15)
    np.testing.assert_allclose(base[::15], truth[::15], atol=1e-9)
    assert np.abs(base - truth).max() > 0.01              # and it is not the capture itself
    eb, r = fidelity.ratios(part, 15, ("slerp",))
    assert eb > 0 and r["slerp"] == pytest.approx(1.0, abs=0.35)
