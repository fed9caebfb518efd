"""Byte-level mutations of real files, drawn by hypothesis (so a failure shrinks to the fewest,
smallest edits that still break a parser).

The edits are the ones a fuzzing sweep found useful on these formats: flipped, inserted and
deleted bytes; repeated and dropped ranges (truncation, doubled blocks); whole lines swapped,
repeated or dropped; and numbers replaced by the values that break parsers — huge, tiny,
negative zero, NaN, infinity, thousands of digits, superscript digits, counts far beyond what
follows.
"""

from __future__ import annotations

import re

from hypothesis import strategies as st

NASTY_WORDS = [
    b"1e308",
    b"-1e308",
    b"1.79e308",
    b"4.9e-324",
    b"-0",
    b"nan",
    b"inf",
    b"-inf",
    b"NaN",
    b"1" + b"0" * 5000,
    b"\xc2\xb2",
    b"\xc2\xb3",
    b"\xd9\xa3",
    b"99999999999999999999",
    b"0",
    b"-1",
    b"1000000000000",
    b"1e6",
    b"0x10",
    b"1_000",
    b"",
    b"{",
    b"}",
    b"#",
    b"\x00",
    b"\xff\xfe",
    b"\xe2\x80\xa8",
    b"\r",
    b"\t\t",
    b"END",
    b"end",
    b"ROOT",
    b"JOINT",
    b"call",
    b"-",
    b"/dev/zero",
    b"x" * 300,
]
#: the floats that found the unbounded readers: just inside and just beyond the one limit on
#: coordinates (±1e12 cm) and angles (±36000°), and far beyond it yet finite
EXTREME_WORDS = [
    b"1e12",
    b"-1e12",
    b"999999999999.9999",
    b"1000000000000.0002",
    b"1e13",
    b"-1e13",
    b"1e200",
    b"-1e200",
    b"36000",
    b"-36000",
    b"36000.000001",
    b"-36000.5",
    b"1e-320",
]
NASTY_WORDS += EXTREME_WORDS
_NUMBER = re.compile(rb"-?\d+(\.\d+)?([eE][-+]?\d+)?")


def _lines(data: bytes) -> list[bytes]:
    return data.split(b"\n")


def apply_edit(data: bytes, edit) -> bytes:
    kind, a, b, word = edit
    n = len(data)
    i = a % (n + 1)
    j = min(n, i + b % 64)
    if kind == "flip" and n:
        k = a % n
        return data[:k] + bytes([data[k] ^ (1 << (b % 8))]) + data[k + 1 :]
    if kind == "insert":
        return data[:i] + word + data[i:]
    if kind == "delete":
        return data[:i] + data[j:]
    if kind == "repeat":
        return data[:j] + data[i:j] * (1 + b % 3) + data[j:]
    if kind == "truncate":
        return data[:i]
    if kind == "number":
        found = list(_NUMBER.finditer(data))
        if not found:
            return data
        m = found[a % len(found)]
        return data[: m.start()] + word + data[m.end() :]
    lines = _lines(data)
    k, m = a % len(lines), b % len(lines)
    if kind == "line-numbers":  # every number of a line: every numeric field of a frame or an OFFSET
        lines[k] = _NUMBER.sub(lambda _: word, lines[k])
        return b"\n".join(lines)
    if kind == "swap-lines":
        lines[k], lines[m] = lines[m], lines[k]
    elif kind == "drop-line":
        del lines[k]
    elif kind == "repeat-line":
        lines[k:k] = [lines[k]] * (1 + b % 50)
    elif kind == "line-word":  # a line's first word replaced (a keyword where a value was, ...)
        parts = lines[k].split(maxsplit=1)
        lines[k] = word + (b" " + parts[1] if len(parts) > 1 else b"")
    return b"\n".join(lines)


KINDS = [
    "flip",
    "insert",
    "delete",
    "repeat",
    "truncate",
    "number",
    "number",
    "swap-lines",
    "drop-line",
    "repeat-line",
    "line-word",
    "line-numbers",
]

#: plain values too: an edit that keeps the file legal reaches the code behind the parser
PLAIN_WORDS = st.one_of(
    st.floats(-1e4, 1e4).map(lambda x: repr(x).encode()), st.integers(0, 120).map(lambda n: str(n).encode())
)
edits = st.tuples(
    st.sampled_from(KINDS),
    st.integers(0, 2**31),
    st.integers(0, 2**31),
    st.one_of(PLAIN_WORDS, st.sampled_from(NASTY_WORDS), st.sampled_from(EXTREME_WORDS), st.binary(max_size=8)),
)


def mutated(seeds: list[bytes]):
    """A strategy: (seed index, mutated bytes) from 1-4 edits of one of ``seeds``."""

    @st.composite
    def build(draw):
        k = draw(st.integers(0, len(seeds) - 1))
        data = seeds[k]
        for edit in draw(st.lists(edits, min_size=1, max_size=4)):
            data = apply_edit(data, edit)
        return k, data

    return build()


#: cases run per parser and how they ended, for the end-of-run report (tests/fuzz/conftest.py)
COUNTS: dict[str, dict[str, int]] = {}


def count(parser: str, outcome: str) -> None:
    c = COUNTS.setdefault(parser, {"accepted": 0, "refused": 0})
    c[outcome] += 1
