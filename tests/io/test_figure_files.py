import pytest

from aohm import DATA_DIR
from aohm.errors import FormatError
from aohm.io.figure import build_skeleton, load_skeleton, parse_names, parse_segments

GOOD = """AOHM-FIGURE 1
joint BASE parent -
    at 0 0 0
    motion spherical twist
    pole 0 1 0
    zero 0 0 1
joint UPPER parent BASE
    at 0 10 0
    motion spherical twist
    pole 0 1 0
    zero 0 0 1
    polygon 40 0  40 120  40 -120
    psi -30 30
joint LOWER parent UPPER
    at 0 30 0
    motion flexion
    pole 0 1 0
    zero 0 0 1
    theta 0 120
    tip 0 50 0
"""


def lines_of(text):
    return text.splitlines()


def mutate(index, new):
    lines = lines_of(GOOD)
    if new is None:
        del lines[index]
    else:
        lines[index] = new
    return "\n".join(lines) + "\n"


def test_the_good_file_loads():
    sk = build_skeleton(GOOD)
    assert sk.names == ("BASE", "UPPER", "LOWER") and sk.effector_names == ("LOWER.end",)


# (line index to change (0-based), replacement or None to delete, expected 1-based line, message part)
BAD = [
    (0, "AOHM-FIGURE 7", 1, "version"),
    (0, "JOINTS", 1, "header"),
    (2, "    at 0 0", 3, "expected 3 numbers"),
    (2, "    at 0 zero 0", 3, "expected a number"),
    (2, "    at 0 nan 0", 3, "not a finite number"),
    (2, "    at 0 inf 0", 3, "not a finite number"),
    (3, "    motion spherical bending", 4, "unknown motion type"),
    (6, "joint UPPER parent NOWHERE", 7, "unknown parent"),
    (6, "joint BASE parent -", 7, "defined twice"),
    (6, "joint UPPER", 7, "expected 'joint NAME parent PARENT'"),
    (11, "    polygon 40 0  40 120", 12, "at least 3"),
    (11, "    polygon 40 0  40 120  40", 12, "odd count"),
    (11, "    polygon 40 0  40 180  40 90  40 -90", 12, "crosses itself"),
    (12, "    psi 30 -30", 13, "greater than max"),
    (12, "    colour red", 13, "unknown property"),
    (12, "    pole 0 1 0", 13, "given twice"),
    (18, "    theta 0 200", 19, "within [-180, 180]"),
    (5, None, 2, "missing 'zero'"),
]


@pytest.mark.parametrize("index,new,line,message", BAD)
def test_bad_joint_files_name_the_line(index, new, line, message):
    with pytest.raises(FormatError) as e:
        build_skeleton(mutate(index, new), "joint.file")
    assert e.value.line == line, str(e.value)
    assert message in e.value.message
    assert str(e.value).startswith(f"joint.file:{line}:")


def test_a_cycle_and_a_second_root_are_refused():
    cyc = GOOD.replace("joint BASE parent -", "joint BASE parent LOWER")
    with pytest.raises(FormatError, match="root|cycle"):
        build_skeleton(cyc)
    loop = (
        GOOD
        + """joint RING1 parent RING2
    at 1 1 1
    motion twist
    pole 0 1 0
    zero 0 0 1
joint RING2 parent RING1
    at 2 2 2
    motion twist
    pole 0 1 0
    zero 0 0 1
"""
    )
    with pytest.raises(FormatError, match="cycle") as e:
        build_skeleton(loop)
    assert e.value.line == 21  # the first joint on the cycle
    two = GOOD.replace("joint UPPER parent BASE", "joint UPPER parent -")
    with pytest.raises(FormatError, match="second root"):
        build_skeleton(two)


def test_seg_and_name_files():
    assert parse_segments("A 3 4\n# comment\nB 1 2  # trailing\n")["B"].depth == 2
    for text, line, part in [
        ("A 3\n", 1, "expected"),
        ("A 3 4\nA 1 1\n", 2, "twice"),
        ("A 3 x\n", 1, "number"),
        ("A 3 -4\n", 1, "positive"),
        ("Z 1 1\n", 1, "unknown"),
    ]:
        with pytest.raises(FormatError) as e:
            parse_segments(text, "seg.file", joints={"A", "B"})
        assert e.value.line == line and part in e.value.message
    with pytest.raises(FormatError) as e:
        parse_names("A Left arm\nB\n", "joint.name", joints={"A", "B"})
    assert e.value.line == 2


def test_default_data_files_load_with_names_and_boxes():
    sk = load_skeleton(DATA_DIR / "joint.file")
    assert sk.display_names[sk.index["LSHOULDER"]] == "Left shoulder"
    assert tuple(sk.segment_shapes[sk.index["WAIST"]]) == (30.0, 18.0)


def test_binary_junk_is_a_format_error(tmp_path):
    p = tmp_path / "joint.file"
    p.write_bytes(b"\x00\x01\x02garbage\xff")
    with pytest.raises(FormatError):
        load_skeleton(p)
