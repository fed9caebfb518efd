"""Bad BVH input: a FormatError naming the line and what was expected, bounded memory, and on the
command line exit status 2 with a one-line message (no traceback)."""

from __future__ import annotations

import tracemalloc
from pathlib import Path

import pytest

from aohm.cli import main
from aohm.errors import FormatError
from aohm.io.bvh import load_bvh
from aohm.io.bvh_parse import parse_bvh

DATA = Path(__file__).parent / "data" / "bvh"

#: file -> (line, words the message must contain)
CASES = {
    "bad_truncated_hierarchy": (12, "ends inside joint Head"),
    "bad_truncated_motion": (26, "expected 12 numbers"),
    "bad_frames_fewer_lines": (26, "Frames: 4 but the file holds only 3"),
    "bad_frames_more_lines": (26, "more frame lines than the 2"),
    "bad_frames_huge": (26, "Frames: 1000000000000 but the file holds only 3"),
    "bad_too_few_numbers": (25, "expected 12 numbers (one per channel), found 11"),
    "bad_too_many_numbers": (25, "expected 12 numbers (one per channel), found 13"),
    "bad_not_a_number": (25, "expected a number, found 'oops'"),
    "bad_nan": (25, "NaN or infinite"),
    "bad_unknown_channel": (9, "unknown channel 'Wrotation'"),
    "bad_joint_outside_root": (2, "JOINT outside any ROOT"),
    "bad_extra_brace": (7, "'}' without a matching '{'"),
    "bad_missing_brace": (10, "ends inside joint Hips (opened on line 2)"),
    "bad_frame_time": (23, "Frame Time"),
    "bad_no_motion": (21, "expected MOTION"),
    "bad_binary_junk": (1, "binary data"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_file_raises_format_error_with_line_and_expectation(name):
    line, words = CASES[name]
    with pytest.raises(FormatError) as err:
        load_bvh(DATA / f"{name}.bvh")
    assert err.value.line == line
    assert words in err.value.message
    assert err.value.path.endswith(f"{name}.bvh")


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_file_on_the_command_line_exits_2_with_one_line(name, capsys):
    assert main(["info", str(DATA / f"{name}.bvh")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("aohm: ") and err.count("\n") == 1 and "Traceback" not in err


def test_a_header_claiming_10_to_the_12_frames_allocates_nothing_from_it():
    text = (DATA / "bad_frames_huge.bvh").read_text()
    tracemalloc.start()
    try:
        with pytest.raises(FormatError):
            parse_bvh(text, "huge.bvh")
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1_000_000


@pytest.mark.parametrize(
    "text, line, words",
    [
        ("", 1, "empty file"),
        ("HIERARCHY\n", 1, "no ROOT"),
        ("hello world\n", 1, "expected 'HIERARCHY'"),
        ("HIERARCHY\nROOT A\n{\n OFFSET 0 0\n}\n", 5, "OFFSET of A: expected a number, found '}'"),
        ("HIERARCHY\nROOT A\n{\n CHANNELS 3 Xrotation\n}\n", 5, "unknown channel '}'"),
        ("HIERARCHY\nROOT A\n{\n CHANNELS 9 Xrotation\n}\n", 4, "expected a count from 0 to 6"),
        ("HIERARCHY\nROOT A\n{\n CHANNELS \u00b2 Xrotation\n}\n", 4, "expected a count from 0 to 6"),
        ("HIERARCHY\nROOT A\n{\n CHANNELS 1 Xrotation\n}\n", 2, "joint A has no OFFSET"),
        ("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Xrotation\n}\n", 5, "listed twice"),
        ("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n WIGGLE\n}\n", 6, "unexpected 'WIGGLE'"),
        ("HIERARCHY\nROOT A\n OFFSET 0 0 0\n", 3, "expected '{'"),
        (
            "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: many\nFrame Time: 0.1\n",
            8,
            "whole number",
        ),
        (
            "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: \u00b2\nFrame Time: 0.1\n",
            8,
            "whole number",
        ),
        ("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\n", 8, "Frame Time"),
        (
            "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1 2\n",
            10,
            "expected 1 numbers",
        ),
        ("HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n\n", 2, "no joint has CHANNELS"),
        (
            "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1é\n",
            10,
            "non-ASCII",
        ),
    ],
)
def test_malformed_text(text, line, words):
    with pytest.raises(FormatError) as err:
        parse_bvh(text, "t.bvh")
    assert err.value.line == line, err.value
    assert words in err.value.message, err.value


def test_a_good_file_still_parses_after_all_that():
    assert len(load_bvh(DATA / "chain.bvh")) == 3


def test_reading_in_small_pieces_gives_the_same_frames_and_the_same_errors(monkeypatch):
    """The MOTION block is read in pieces of whole lines; the piece size must not matter."""
    import aohm.io.bvh_parse as bvh_parse

    whole = {}
    for f in sorted(DATA.glob("*.bvh")):
        try:
            film = load_bvh(f)
            whole[f] = (film.roots, film.angles)
        except FormatError as e:
            whole[f] = str(e)
    monkeypatch.setattr(bvh_parse, "CHUNK", 7)
    for f, expected in whole.items():
        try:
            film = load_bvh(f)
            got = (film.roots, film.angles)
        except FormatError as e:
            got = str(e)
        if isinstance(expected, str):
            assert got == expected, f.name
        else:
            assert not isinstance(got, str), got
            for a, b in zip(got, expected):
                assert (a == b).all(), f.name


@pytest.mark.parametrize(
    "junk, line, words",
    [
        (b"HIERARCHY\nROOT \xff\xfe\n", 2, "not UTF-8"),
        ("\u00e9\u4e2d\u6587 random text\n".encode(), 1, "expected 'HIERARCHY'"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", 1, "binary data"),
    ],
)
def test_junk_that_is_not_bvh(tmp_path, junk, line, words):
    p = tmp_path / "junk.bvh"
    p.write_bytes(junk)
    with pytest.raises(FormatError) as err:
        load_bvh(p)
    assert err.value.line == line and words in err.value.message
