"""The MOTION numbers: the fast reader (orjson) gives exactly what ``float`` gives for every
word, whatever the layout, and hands anything it cannot read exactly to the careful reader."""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aohm.errors import FormatError
from aohm.io.bvh_parse import parse_bvh
from aohm.io.decimals import read_rows, shortest_rows


def capture_text(columns: int, body: str) -> str:
    joints, rest = [], columns
    k = 0
    while rest:
        n = min(3, rest)
        # position channels: their limit (±1e12 cm, aohm.io.bounds) is far beyond the ±1e6 drawn
        names = ("Xposition", "Yposition", "Zposition")[:n]
        head = "ROOT" if k == 0 else "JOINT"
        joints.append(
            f"{'  ' * k}{head} J{k}\n{'  ' * k}{{\n{'  ' * k}  OFFSET 0 {k + 1} 0\n"
            f"{'  ' * k}  CHANNELS {n} {' '.join(names)}\n"
        )
        rest -= n
        k += 1
    closing = "".join(f"{'  ' * i}}}\n" for i in reversed(range(k)))
    lines = sum(1 for line in body.splitlines() if line.strip())
    return f"HIERARCHY\n{''.join(joints)}{closing}MOTION\nFrames: {lines}\nFrame Time: 0.01\n{body}"


def bits(a) -> list[int]:
    return [struct.unpack("<q", struct.pack("<d", float(x)))[0] for x in np.ravel(a)]


finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e6, max_value=1e6)


@st.composite
def written(draw, x: float) -> str:
    """One way an exporter writes x (all of them read by ``float``)."""
    style = draw(st.sampled_from(["repr", "fixed", "exp", "int", "plus", "point"]))
    if style == "repr":
        return repr(x)
    if style == "fixed":
        return f"{x:.{draw(st.integers(0, 9))}f}"
    if style == "exp":
        return f"{x:.{draw(st.integers(0, 12))}{draw(st.sampled_from('eE'))}}"
    if style == "int":
        return str(int(x)) if x != 0 else draw(st.sampled_from(["0", "-0", "00"]))
    if style == "plus":
        return "+" + repr(abs(x))
    return f"{x:.2f}".replace("0.", ".", 1) if abs(x) < 1 else f"{x:.0f}."


@st.composite
def motion_blocks(draw):
    columns = draw(st.integers(1, 9))
    frames = draw(st.integers(1, 6))
    words = [[draw(written(draw(finite))) for _ in range(columns)] for _ in range(frames)]
    plain = draw(st.booleans())  # the common layout: the fast path's first try
    gaps = [" "] if plain else [" ", "  ", "\t", " \t ", "   "]
    eol = "\n" if plain else draw(st.sampled_from(["\n", "\r\n", " \n", "\t\n", "  \r\n"]))
    lines = []
    for row in words:
        lead = "" if plain else draw(st.sampled_from(["", " ", "\t"]))
        tail = draw(st.sampled_from(["", " "]))
        lines.append(
            lead
            + "".join(w + (draw(st.sampled_from(gaps)) if i < columns - 1 else "") for i, w in enumerate(row))
            + tail
        )
        if not plain and draw(st.integers(0, 4)) == 0:
            lines.append(draw(st.sampled_from(["", "  ", "\t"])))  # a blank line between frames
    return columns, words, eol.join(lines) + draw(st.sampled_from(["", eol]))


@given(motion_blocks())
def test_every_number_is_what_float_reads_to_the_bit(block):
    columns, words, body = block
    capture = parse_bvh(capture_text(columns, body), "t.bvh")
    expected = [[float(w) for w in row] for row in words]
    assert capture.motion.shape == (len(words), columns)
    assert bits(capture.motion) == bits(expected)  # -0 stays -0


def test_the_plain_layout_is_read_by_the_fast_reader():
    body = "1.5 -0.25 3\n4 5e-3 -6.125 \n"
    values = read_rows(body)
    assert values is not None and values.tolist() == [[1.5, -0.25, 3.0], [4.0, 0.005, -6.125]]


@pytest.mark.parametrize(
    "body",
    [
        "1 -0 2\n",  # JSON reads -0 as the integer 0: the sign would be lost
        "+1 2 3\n",
        ".5 2 3\n",
        "5. 2 3\n",
        "nan 2 3\n",
        "1 2\n3 4 5\n",
        "1e999 2 3\n",
        "[1, 2, 3]\n",
        "1,2 3 4\n",
        "true 2 3\n",
        "null 2 3\n",
        '"1" 2 3\n',
        "{} 2 3\n",
    ],
)
def test_what_json_cannot_read_exactly_is_left_to_the_careful_reader(body):
    values = read_rows(body)
    if values is not None:  # 1e999 may come back as inf; the finite check refuses it later
        assert not np.isfinite(values).all()


@pytest.mark.parametrize(
    "line, words",
    [
        ("1,2 3 4", "expected a number, found '1,2'"),  # a comma is not a separator in BVH
        ("1 2,3", "expected 3 numbers"),
        ("[1 2 3]", "expected a number, found '[1'"),
        ("1 null 3", "expected a number, found 'null'"),
        ("1 true 3", "expected a number, found 'true'"),
        ("1 2 1e999", "NaN or infinite"),
        ("1 2 Infinity", "NaN or infinite"),
    ],
)
def test_json_words_in_a_frame_line_are_errors_on_their_line(line, words):
    text = capture_text(3, f"0 0 0\n{line}\n0 0 0\n")
    with pytest.raises(FormatError) as err:
        parse_bvh(text, "t.bvh")
    assert err.value.line == 11, err.value  # the second frame line
    assert words in err.value.message, err.value


def test_minus_zero_keeps_its_sign():
    capture = parse_bvh(capture_text(3, "-0 0 -0.0\n"), "t.bvh")
    assert [math.copysign(1, x) for x in capture.motion[0]] == [-1, 1, -1]


def test_a_carriage_return_inside_a_line_never_joins_two_numbers():
    values = read_rows("1\r2 3\r\n4 5 6\r\n")
    assert values is not None and values.tolist() == [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]


any_finite = st.floats(allow_nan=False, allow_infinity=False)


def significant(word: str) -> str:
    """A decimal's significant digits: no sign, point, exponent, or leading and trailing zeros."""
    return word.lower().split("e")[0].replace("-", "").replace(".", "").strip("0")


@given(st.lists(st.lists(any_finite, min_size=3, max_size=3), min_size=1, max_size=8))
def test_written_rows_are_each_number_s_shortest_decimal_and_read_back_to_the_bit(rows):
    table = np.array(rows, float)
    lines = shortest_rows(table)
    words = [line.split(" ") for line in lines]
    assert bits([[float(w) for w in row] for row in words]) == bits(table)
    # the significant digits are repr's (the shortest round trip); only the notation differs
    # (0.00006103515625 where repr writes 6.103515625e-05)
    assert all(significant(w) == significant(repr(x)) for row, xs in zip(words, rows) for w, x in zip(row, xs))
    back = read_rows("\n".join(lines))
    assert back is not None and bits(back) == bits(table)


def test_a_table_with_nan_or_infinity_is_not_written_as_json():
    assert shortest_rows(np.array([[1.0, np.nan]])) is None
    assert shortest_rows(np.array([[np.inf, 1.0]])) is None
    assert shortest_rows(np.zeros((0, 3))) is None


def test_a_film_of_extreme_numbers_saves_and_loads_to_the_bit(tmp_path):
    from aohm.io.figure import default_skeleton
    from aohm.io.film import load_film, save_film
    from aohm.model.film import Film

    sk = default_skeleton()
    angles = np.broadcast_to(sk.rest_state, (4, len(sk), 3)).copy()
    angles[0, 1] = [5e-324, -0.0, 1e-7]
    angles[1, 2] = [179.99999999999997, -12.000000000000002, 1e-300]
    # the extremes within the one limit of ±1e12 cm (aohm.io.bounds): beyond it a film is refused
    roots = np.array([[1e12, -0.0, 0.1], [2.5e-10, 3.0, -4.0], [0.0, 0.0, 9.999999999999999e11], [1e-300, -1e12, 7.0]])
    film = Film(sk, roots, angles, keys=[True, False, True, False])
    save_film(film, tmp_path / "x.film")
    back = load_film(tmp_path / "x.film")
    assert bits(back.roots) == bits(roots) and bits(back.angles) == bits(angles)
    assert back.keys.tolist() == [True, False, True, False]
