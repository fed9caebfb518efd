"""joint.file text from a Skeleton (aohm.io.figure_writer), which films of captures embed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aohm.io.bvh import load_bvh
from aohm.io.figure import build_skeleton, default_skeleton, load_skeleton
from aohm.io.figure_writer import figure_text

TESTS = Path(__file__).resolve().parents[1]
ARRAYS = (
    "parents",
    "rest_positions",
    "offsets",
    "limit_frames",
    "rest_state",
    "rest_correction",
    "free",
    "flexion",
    "axis_child",
    "segment_vectors",
    "effector_joints",
    "effector_offsets",
)


def same_figure(a, b):
    assert a.names == b.names and a.motions == b.motions and a.limits == b.limits
    assert a.effector_names == b.effector_names
    for key in ARRAYS:
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key), err_msg=key)


@pytest.mark.parametrize("figure", ["default", "arm", "capture"])
def test_written_figure_reads_back_identical(figure):
    sk = {
        "default": default_skeleton,
        "arm": lambda: load_skeleton(TESTS / "data" / "arm" / "joint.file"),
        "capture": lambda: load_bvh(TESTS / "io" / "data" / "bvh" / "mixed_orders.bvh").skeleton,
    }[figure]()
    text = figure_text(sk, comment="a test\nof two lines")
    assert text.startswith("AOHM-FIGURE 1\n# a test\n# of two lines\n")
    back = build_skeleton(text)
    same_figure(sk, back)
    assert figure_text(back, comment="a test\nof two lines") == text  # a fixed point
