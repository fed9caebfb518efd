"""The shared pieces of the text formats: the one comment rule, and a table of numbers written
by ``fmt_number``'s rule (the film's frame lines) exactly as ``fmt_number`` writes each number,
read back bit for bit."""

from __future__ import annotations

from decimal import Decimal

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from aohm.io.film import parse_film
from aohm.io.text import content, content_lines, fmt_lines, fmt_number

finite = st.floats(allow_nan=False, allow_infinity=False)
tables = arrays(
    np.float64,
    st.tuples(st.integers(1, 6), st.integers(1, 5)),
    elements=st.one_of(finite, st.sampled_from([0.0, -0.0, 6.0, -100.0, 1e16, 1e-7, 0.5])),
)


@settings(max_examples=200, deadline=None)
@given(tables)
def test_a_table_is_written_as_fmt_number_writes_each_number(table):
    rows = fmt_lines(table).split("\n")
    assert len(rows) == len(table)
    for row, values in zip(rows, table):
        words = row.split(" ")
        assert len(words) == len(values)
        for word, x in zip(words, values):
            # the same decimal as fmt_number's, in orjson's notation ('1e-7', '0.00006103515625'
            # where repr writes '1e-07', '6.103515625e-05')
            assert Decimal(word) == Decimal(fmt_number(x))
            assert float(word) == x and np.signbit(float(word)) == np.signbit(x)
            assert not word.endswith(".0")


def test_a_table_with_a_nan_is_written_number_by_number():
    assert fmt_lines(np.array([[1.0, np.nan, -0.0]])) == "1 nan -0"


def test_prefixed_lines_keep_their_prefix_and_cut_every_point_zero():
    table = np.array([[6.0, -0.0, 1.05], [10.0, 0.5, 100.0]])
    assert fmt_lines(table, ["K ", "I "]) == "K 6 -0 1.05\nI 10 0.5 100"


def test_the_comment_rule_is_one():
    assert content("  K 1 2 # a note # more ") == "K 1 2"
    assert content("# only a note") == ""
    text = "a b\n\n  # note\nc # d\n"
    assert list(content_lines(text)) == [(1, ["a", "b"]), (4, ["c"])]
    assert list(content_lines(text.splitlines(), first_line=10)) == [(10, ["a", "b"]), (13, ["c"])]


def test_frame_lines_with_comments_tabs_and_blank_lines_read_as_the_plain_ones(tmp_path):
    plain = (
        "AOHM-FILM 3\nfps 25\nfigure default\njoints 18 "
        + " ".join(_names())
        + "\nframes 2\n"
        + "K "
        + " ".join(["0"] * 57)
        + "\n"
        + "K "
        + " ".join(["1.5"] * 57)
        + "\n"
    )
    lines = plain.splitlines()
    noisy = (
        "\n".join(
            lines[:5] + ["", "# the frames", "K\t" + lines[5][2:] + "   # first key", "  ", lines[6].replace(" ", "  ")]
        )
        + "\n"
    )
    a, b = parse_film(plain, "plain.film"), parse_film(noisy, "noisy.film")
    assert a.angles.tobytes() == b.angles.tobytes() and a.roots.tobytes() == b.roots.tobytes()
    assert b.source[1].tolist() == [8, 10]  # the frames' own lines, for messages


def _names():
    from aohm.io.figure import default_skeleton

    return default_skeleton().names
