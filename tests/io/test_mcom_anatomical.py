"""The anatomical form of a rotation in a menu-command file: `rotate LHIP flexion to 30` beside
`rotate LHIP theta to 30`; an axis the joint lacks or an unknown word is the file and line,
and only that command is skipped."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.errors import FormatError
from aohm.io.mcom import mcom_text, parse_mcom
from aohm.model.anatomy import anatomical
from aohm.model.pose import Pose
from aohm.motion import apply_command
from aohm.motion.library import command_of

TEXT = """AOHM-MENU-COMMANDS 1
command LIFT-KNEE
    rotate LHIP flexion to 30
    rotate LHIP abduction to 10
    rotate LKNEE flexion by 45
end

command BAD-AXIS
    rotate LKNEE abduction to 5
end

command BAD-WORD
    rotate LHIP sideways to 5
end

command STILL-READ
    rotate LHIP theta to 45
end
"""


@pytest.fixture
def parsed(skeleton):
    return parse_mcom(TEXT, "mine.file", joints=skeleton.names, points=skeleton.effector_names)


def test_the_anatomical_form_reads_beside_the_thesis_form(parsed):
    commands, _ = parsed
    assert [c.name for c in commands] == ["LIFT-KNEE", "STILL-READ"]
    ops = commands[0].operations
    assert [(o.joint, o.axis, o.values, o.relative) for o in ops] == [
        ("LHIP", "flexion", (30.0,), False),
        ("LHIP", "abduction", (10.0,), False),
        ("LKNEE", "flexion", (45.0,), True),
    ]
    assert commands[1].operations[0].axis == 1


def test_an_axis_the_joint_lacks_gives_file_and_line_and_skips_the_command(parsed):
    _, errors = parsed
    bad = next(e for e in errors if e.command == "BAD-AXIS")
    assert isinstance(bad, FormatError) and bad.path == "mine.file" and bad.line == 9
    assert "LKNEE has no abduction" in bad.message and "flexion, rotation" in bad.message


def test_an_unknown_axis_word_gives_file_and_line_and_skips_the_command(parsed):
    _, errors = parsed
    bad = next(e for e in errors if e.command == "BAD-WORD")
    assert bad.line == 13 and "'sideways'" in bad.message and "flexion" in bad.message and "theta" in bad.message
    assert len(errors) == 2


def test_a_joint_without_anatomical_axes_is_told_so():
    _, errors = parse_mcom("AOHM-MENU-COMMANDS 1\ncommand X\n    rotate Hips flexion to 5\nend\n", "c.file")
    assert errors[0].line == 3 and "Hips has no anatomical axes" in errors[0].message


def test_anatomical_rotations_are_written_back_as_they_were_read(parsed):
    commands, _ = parsed
    again, errors = parse_mcom(mcom_text(commands), "again.file")
    assert not errors
    assert [o for c in again for o in c.operations] == [o for c in commands for o in c.operations]
    assert "rotate LHIP flexion to 30" in mcom_text(commands)


def test_the_command_sets_the_anatomical_values_and_holds_the_others(skeleton, parsed):
    commands, _ = parsed
    start = Pose.initial(skeleton)
    knee = skeleton.index["LKNEE"]
    start.angles[knee] = [20.0, 0.0, 10.0]  # a bent, twisted knee: 'by 45' adds to its flexion
    result = apply_command(skeleton, start, command_of(commands[0], system=False))
    assert result.ok
    hip = skeleton.index["LHIP"]
    assert np.allclose(anatomical(skeleton, hip, result.pose.angles[hip]), [30, 10, 0], atol=1e-9)
    assert np.allclose(anatomical(skeleton, knee, result.pose.angles[knee]), [65, 10], atol=1e-9)
