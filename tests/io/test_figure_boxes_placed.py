"""A segment's box placed by seg.file ('from X Y Z to X Y Z'): the default figure's feet run
from the heel to the toe on the floor."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.errors import FormatError
from aohm.io.figure import default_skeleton, parse_segments
from aohm.io.figure_writer import segment_text
from aohm.kinematics.fk import box_corners, forward_pose
from aohm.model.pose import Pose


@pytest.mark.parametrize("side", ["L", "R"])
def test_the_default_figures_foot_has_its_heel_and_sole_on_the_floor(side):
    sk = default_skeleton()
    posed = forward_pose(sk, Pose.initial(sk))
    j = sk.joint_index(f"{side}ANKLE")
    corners = box_corners(sk)[j].reshape(-1, 3) + posed.positions[j]  # the rest pose: no rotation
    floor = float(np.min(posed.effectors[:, 1]))  # the toe tips stand on it
    ankle = posed.positions[j]
    low = corners[corners[:, 1] < ankle[1] - 1]
    assert len(low) == 4 and np.allclose(low[:, 1], floor)  # a flat sole on the floor
    toe = posed.effectors[list(sk.effector_joints).index(j)]
    assert corners[:, 2].min() <= ankle[2] - 4  # a heel behind the ankle
    assert corners[:, 2].max() == pytest.approx(toe[2])  # to the toe
    assert corners[:, 1].max() == pytest.approx(ankle[1])  # up to the ankle, no gap


def test_a_placed_box_reads_and_writes_back_and_a_bad_one_is_a_format_error():
    sk = default_skeleton()
    again = parse_segments(segment_text(sk), joints=sk.names)
    assert again["LANKLE"].start == (0.0, -4.0, -5.0) and again["LANKLE"].end == (0.0, -4.0, 15.0)
    assert again["LKNEE"].start is None
    with pytest.raises(FormatError) as e:
        parse_segments("LANKLE 9 8 from 0 -4 -5 into 0 -4 15\n", "seg.file", joints=sk.names)
    assert e.value.line == 1 and "from X Y Z to X Y Z" in str(e.value)
    with pytest.raises(FormatError):
        parse_segments("LANKLE 9 8 from 0 1 2 to 0 1 2\n", "seg.file", joints=sk.names)
