"""The policies (aohm/policy.py). Budgets instead of luck: every reader ends a hostile file
with a FormatError that names its limit; nothing hangs on a device or a FIFO, nothing
overflows into NaN. A missing file has one wording, and the module stands below every room."""

from __future__ import annotations

import ast
import os
import threading
from pathlib import Path

import numpy as np
import pytest

from aohm import DATA_DIR
import aohm.errors
from aohm.errors import AohmError, FormatError
from aohm import policy
from aohm.io.path_file import load_paths, parse_paths
from aohm.io.bvh import read_bvh
from aohm.io.bvh_parse import parse_bvh
from aohm.io.figure import build_skeleton, load_skeleton
from aohm.io.film import load_film, parse_film
from aohm.io.text import read_bytes, read_text
from aohm.motion.library import load_library

FILMS = DATA_DIR.parent / "films"
BVH_SAMPLE = os.path.join(os.path.dirname(__file__), "io", "data", "bvh", "antipode.bvh")
HUGE = "1" + "0" * 5000  # more digits than Python's int() converts (4300)


def _wave_with(key: str, value: str) -> str:
    lines = (FILMS / "wave.film").read_text().splitlines()
    out = []
    for ln in lines:
        if ln.startswith(key + " "):
            rest = ln.split()[2:] if key == "joints" else []
            ln = " ".join([key, value, *rest])
        out.append(ln)
    return "\n".join(out) + "\n"


# --- defect 1: counts of thousands of digits ---------------------------------------------------
@pytest.mark.parametrize("key", ["frames", "joints"])
def test_film_count_with_thousands_of_digits_is_a_format_error(key):
    with pytest.raises(FormatError) as e:
        parse_film(_wave_with(key, HUGE), "huge.film")
    assert e.value.line is not None and "digits" in e.value.message


def test_bvh_frames_and_channels_with_thousands_of_digits_are_format_errors():
    text = open(BVH_SAMPLE).read()
    with pytest.raises(FormatError, match="Frames: .*digits"):
        parse_bvh(text.replace("Frames: 4", "Frames: " + HUGE), "huge.bvh")
    bad = text.replace("CHANNELS 3", "CHANNELS " + HUGE, 1)
    with pytest.raises(FormatError, match="CHANNELS of .*count from 0 to 6"):
        parse_bvh(bad, "huge.bvh")


PATH_TEXT = "AOHM-PATH 1\npath LANKLE from {}\n start tangent 0 0 0\n end tangent 0 0 0\n"


@pytest.mark.parametrize("word", [HUGE, "1²", "³", "٣"])
def test_path_file_frame_number_must_be_plain_short_digits(word, skeleton):
    """Defects 1 and 2: a huge 'from' and a superscript digit are refused, naming the line."""
    with pytest.raises(FormatError) as e:
        parse_paths(PATH_TEXT.format(word), "p.path", skeleton)
    assert e.value.line == 2 and "frame number" in e.value.message


# --- defect 3: a figure name the file system refuses -----------------------------------------
def test_film_naming_an_overlong_figure_file_is_a_format_error(tmp_path):
    text = _wave_with("figure", "x" * 300 + ".file")
    p = tmp_path / "long.film"
    p.write_text(text)
    with pytest.raises(FormatError) as e:
        load_film(p)
    assert e.value.line == 3


@pytest.mark.parametrize("command", [["info"], ["pose"], ["gui", "--screenshot", "x.png"]])
def test_an_overlong_name_on_the_command_line_is_a_message(command, tmp_path, capsys):
    from aohm.cli import main

    name = str(tmp_path / ("x" * 300 + ".film"))
    assert main([*command[:1], name, *command[1:]]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "too long" in err.lower()


def test_the_editor_opening_an_overlong_name_is_a_message(tmp_path):
    from aohm.editor.files import open_film
    from aohm.errors import AohmError

    with pytest.raises(AohmError):
        open_film(tmp_path / ("x" * 300 + ".film"))


# --- defect 4: huge finite numbers that would overflow -----------------------------------------
def test_bvh_offsets_adding_up_to_infinity_are_refused():
    text = (
        open(BVH_SAMPLE)
        .read()
        .replace("OFFSET 0 -30 0", "OFFSET 1e308 0 0")
        .replace("OFFSET 0 -25 0", "OFFSET 1e308 0 0")
    )
    capture = parse_bvh(text, "big.bvh")
    from aohm.io.bvh import capture_film

    with pytest.raises(FormatError, match="beyond"):
        capture_film(capture, "big.bvh")


def _figure_lines():
    return (DATA_DIR / "joint.file").read_text().splitlines()


@pytest.mark.parametrize("key,value", [("zero", "1.79e308 0 0"), ("pole", "0 1e300 0"), ("at", "1e308 0 0")])
def test_figure_coordinates_beyond_the_limit_are_refused(key, value):
    lines = _figure_lines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:1] == [key])
    lines[k] = f"    {key} {value}"
    with pytest.raises(FormatError) as e:
        build_skeleton("\n".join(lines), "big.file")
    assert e.value.line == k + 1 and f"beyond ±{policy.MAX_COORDINATE:g}" in e.value.message


def test_figure_at_plus_and_minus_1e308_is_refused_not_infinite():
    lines = _figure_lines()
    ats = [i for i, ln in enumerate(lines) if ln.split()[:1] == ["at"]]
    lines[ats[0]] = "    at 1e308 0 0"
    lines[ats[1]] = "    at -1e308 0 0"
    with pytest.raises(FormatError, match="beyond"):
        build_skeleton("\n".join(lines), "big.file")


# --- defect 5: quadratic checks on huge lists ------------------------------------------------
def _chain(n: int, root_children: bool = False) -> str:
    out = ["AOHM-FIGURE 1"]
    for i in range(n):
        parent = "-" if i == 0 else ("J0" if root_children else f"J{i - 1}")
        out += [f"joint J{i} parent {parent}", f"  at 0 {i} 0", "  motion spherical", "  pole 0 1 0", "  zero 0 0 1"]
    return "\n".join(out) + "\n"


def test_a_deep_chain_is_refused_at_the_nesting_limit():
    with pytest.raises(FormatError, match=f"more than the {policy.MAX_NESTING_DEPTH}"):
        build_skeleton(_chain(policy.MAX_NESTING_DEPTH + 5), "chain.file")


def test_a_wide_tree_within_the_joint_limit_loads():
    sk = build_skeleton(_chain(3000, root_children=True), "star.file")
    assert len(sk) == 3000


def test_more_joints_than_the_limit_are_refused():
    text = _chain(policy.MAX_JOINTS + 1, root_children=True)
    with pytest.raises(FormatError, match=f"more than {policy.MAX_JOINTS} joints"):
        build_skeleton(text, "many.file")


def test_a_polygon_with_too_many_vertices_is_refused_before_the_crossing_check():
    lines = _figure_lines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:1] == ["polygon"])
    n = 10_000
    phis = np.linspace(-180, 180, n, endpoint=False)
    lines[k] = "    polygon " + " ".join(f"30 {p:.6f}" for p in phis)
    with pytest.raises(FormatError) as e:
        build_skeleton("\n".join(lines), "poly.file")
    assert e.value.line == k + 1 and f"{n} vertices" in e.value.message


def test_bvh_nesting_deeper_than_the_limit_is_refused():
    depth = policy.MAX_NESTING_DEPTH + 1
    head = ["HIERARCHY"] + [
        f"{'ROOT' if i == 0 else 'JOINT'} J{i}\n{{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation" for i in range(depth)
    ]
    text = "\n".join(head) + "\n" + "}\n" * depth + "MOTION\nFrames: 0\nFrame Time: 0.04\n"
    with pytest.raises(FormatError, match=f"nested more than {policy.MAX_NESTING_DEPTH}"):
        parse_bvh(text, "deep.bvh")


# --- defect 6: devices and FIFOs --------------------------------------------------------------
@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero on this system")
def test_a_device_is_not_read_even_through_a_link(tmp_path, skeleton):
    link = tmp_path / "zero.film"
    link.symlink_to("/dev/zero")
    for load in (load_film, load_skeleton, read_bvh, lambda p: load_paths(p, skeleton)):
        with pytest.raises(FormatError, match="not a regular file"):
            load(link)
    _, errors = load_library(user_path=link)
    assert any("not a regular file" in str(e) for e in errors)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
def test_a_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "pipe.film"
    os.mkfifo(fifo)
    result = {}

    def read():
        try:
            load_film(fifo)
        except FormatError as e:
            result["error"] = e

    t = threading.Thread(target=read, daemon=True)
    t.start()
    t.join(20)
    if t.is_alive():  # unblock the reader so the test run can end, then fail
        with open(fifo, "w"):
            pass
        pytest.fail("reading a FIFO blocked")
    assert "not a regular file" in str(result["error"])


def test_bytes_are_counted_while_reading(tmp_path):
    p = tmp_path / "big.film"
    p.write_bytes(b"x" * 5000)
    assert len(read_bytes(p, limit=5000)) == 5000
    with pytest.raises(FormatError, match="more than 4999 bytes"):
        read_text(p, limit=4999)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero on this system")
def test_a_device_asked_for_is_read_within_the_budget():
    with pytest.raises(FormatError, match="more than 1000 bytes"):
        read_bytes("/dev/zero", limit=1000, special=True)


def test_the_policy_module_stands_below_every_room():
    """Every layer reads the policies, so the module imports nothing of the program's but its
    errors (which import nothing either): the model, at the bottom, can read it."""
    for module in (policy, aohm.errors):
        tree = ast.parse(Path(module.__file__).read_text())
        names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        names |= {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
        assert {n for n in names if n.startswith("aohm")} <= {"aohm.errors"}, module.__name__


def test_a_missing_file_has_one_wording(tmp_path):
    gone = tmp_path / "gone.film"
    with pytest.raises(AohmError) as said:
        policy.existing(gone)
    assert str(said.value).endswith(f"{gone}: {policy.NO_SUCH_FILE}")
    with pytest.raises(FormatError) as read:
        read_text(gone)
    assert read.value.message == policy.NO_SUCH_FILE
    assert policy.existing(None) is None and policy.existing(tmp_path) == tmp_path
