"""The joint path file (aohm/io/path_file.py, docs/formats.md)."""

from __future__ import annotations

import numpy as np
import pytest

from aohm.errors import FormatError
from aohm.io.path_file import load_paths, parse_paths, paths_text, save_paths

GOOD = """AOHM-PATH 1
# the left ankle steps between key-frames 1 and 11
path LANKLE from 1 to 11
    start  tangent   0 40 60
    point  9 14 25   tangent 0 0 60     # the top of the step
    point  9 10 35   tangent 0 -20 40
    end    tangent   0 -40 60
path RWRIST from 11
    start tangent 1 2 3
    end tangent -1 -2 -3
"""


def test_a_path_file_reads_into_joint_paths(skeleton):
    paths = parse_paths(GOOD, "step.path", skeleton)
    (ankle,), (wrist,) = paths["LANKLE"], paths["RWRIST"]
    assert (ankle.start, ankle.end, wrist.start, wrist.end) == (1, 11, 11, None)
    np.testing.assert_array_equal(ankle.points, [[9, 14, 25], [9, 10, 35]])
    np.testing.assert_array_equal(ankle.tangents, [[0, 40, 60], [0, 0, 60], [0, -20, 40], [0, -40, 60]])
    assert wrist.points.shape == (0, 3)


def test_writing_and_reading_back_gives_the_same_paths(skeleton, tmp_path):
    paths = parse_paths(GOOD, "step.path", skeleton)
    save_paths(paths, tmp_path / "again.path")
    again = load_paths(tmp_path / "again.path", skeleton)
    assert paths_text(again) == paths_text(paths)
    for name in paths:
        for a, b in zip(paths[name], again[name]):
            np.testing.assert_array_equal(a.points, b.points)
            np.testing.assert_array_equal(a.tangents, b.tangents)
            assert (a.start, a.end) == (b.start, b.end)


@pytest.mark.parametrize(
    "text, line, words",
    [
        ("", 1, "empty file"),
        ("AOHM-FILM 1\n", 1, "expected the header"),
        ("AOHM-PATH 2\n", 1, "unsupported path file version"),
        ("AOHM-PATH 1\npath LTOE from 1\n start tangent 0 0 0\n end tangent 0 0 0\n", 2, "unknown joint 'LTOE'"),
        ("AOHM-PATH 1\npath LANKLE from one\n", 2, "frame number"),
        ("AOHM-PATH 1\npath LANKLE from 3 to 2\n", 2, "must come after"),
        (
            "AOHM-PATH 1\npath LANKLE from 1\n start tangent 0 x 0\n end tangent 0 0 0\n",
            3,
            "expected a number, found 'x'",
        ),
        ("AOHM-PATH 1\npath LANKLE from 1\n start tangent 0 nan 0\n end tangent 0 0 0\n", 3, "not a finite number"),
        ("AOHM-PATH 1\npath LANKLE from 1\n start tangent 0 0\n", 3, "expected 'start tangent"),
        ("AOHM-PATH 1\npath LANKLE from 1\n start tangent 0 0 0\n point 1 2 3\n", 4, "point X Y Z tangent"),
        ("AOHM-PATH 1\npath LANKLE from 1\n start tangent 0 0 0\n", 2, "no 'end tangent'"),
        ("AOHM-PATH 1\npath LANKLE from 1\n end tangent 0 0 0\n", 2, "no 'start tangent'"),
        ("AOHM-PATH 1\n point 1 2 3 tangent 0 0 0\n", 2, "before any 'path"),
        ("AOHM-PATH 1\npath LANKLE from 1\n wiggle 3\n", 3, "unknown line 'wiggle'"),
        ("AOHM-PATH 1\n", 1, "no 'path JOINT from FRAME'"),
    ],
)
def test_bad_path_files_name_the_file_and_line(skeleton, text, line, words):
    with pytest.raises(FormatError, match=words) as e:
        parse_paths(text, "bad.path", skeleton)
    assert e.value.line == line and e.value.path == "bad.path"


def test_a_missing_file_is_a_format_error(tmp_path):
    with pytest.raises(FormatError, match="no such file"):
        load_paths(tmp_path / "none.path")
