"""Tables of floats as decimal text, both ways, through orjson's number reader and writer.

BVH MOTION blocks and film frame lines are lines of decimals: ``read_rows`` reads them about
three times faster than numpy's C text reader, ``shortest_rows`` writes them sixteen times
faster than ``repr``, and both are exact: the reader is correctly rounded and the writer
gives each float's shortest round-trip decimal, so text → float → text keeps every bit.
"""

from __future__ import annotations

import itertools
import re

import numpy as np
import orjson

#: Characters that carry JSON structure, and the letters of its words (true, false, null all
#: hold a 'u' or an 'l'): a piece holding any of them is not read as JSON, so every bracket and
#: comma the JSON text has is one this reader put there, and every value it reads is a number.
_NOT_NUMBERS = ("[", "]", ",", "{", "}", '"', ":", "u", "l")


def read_rows(piece: str) -> np.ndarray | None:
    """The numbers of whole lines of text as rows (n, width), or None: the caller's own reader
    then takes the text (and names the line of whatever is wrong with it).

    Why JSON: a line of numbers is a list of decimals, and orjson's number reader converts
    them about three times faster than numpy's C text reader (the six-channel walk's
    MOTION took 31 of the import's 60 ms in ``loadtxt``), correctly rounded, so the values
    are the same to the bit. Each line becomes a JSON list; a piece in the plain layout (one
    space between numbers, maybe one after the last, LF) goes straight in, any other
    whitespace is first brought to that layout (blank lines dropped, as ``loadtxt`` does).
    JSON's numbers are a subset of what ``float`` reads, so anything outside it (``+1``,
    ``.5``, ``nan``, ``1.``, a word, a ragged line) makes this return None; so does ``-0``
    written as an integer, which JSON would read as the integer 0 and lose the sign."""
    if any(c in piece for c in _NOT_NUMBERS):
        return None
    if "\t" in piece or "\r" in piece or "\v" in piece or "\f" in piece:
        return _json_rows(_plain_layout(piece))
    values = _json_rows(piece)
    return values if values is not None else _json_rows(_plain_layout(piece))


def _plain_layout(text: str) -> str:
    """Whitespace brought to one space between numbers and one LF between lines (a CR that
    ends no line is a space, so two numbers never run together)."""
    text = text.replace("\r\n", "\n").replace("\r", " ").replace("\t", " ").replace("\v", " ").replace("\f", " ")
    while "  " in text:
        text = text.replace("  ", " ")
    text = text.replace(" \n", "\n").replace("\n ", "\n")
    while "\n\n" in text:
        text = text.replace("\n\n", "\n")
    return text


_SIGNED_ZERO = re.compile(r"-0[,\]]")


def _json_rows(text: str) -> np.ndarray | None:
    """Lines in the plain layout read as JSON lists, or None if they do not make equal rows."""
    text = "[[" + text.replace(" \n", "\n").strip(" \n").replace(" ", ",").replace("\n", "],[") + "]]"
    if _SIGNED_ZERO.search(text):
        return None
    try:
        rows = orjson.loads(text)
    except orjson.JSONDecodeError:
        return None
    width = len(rows[0])
    if width == 0 or any(len(row) != width for row in rows):
        return None
    try:
        values = np.fromiter(itertools.chain.from_iterable(rows), dtype=np.float64, count=len(rows) * width)
    except (TypeError, ValueError, OverflowError):
        return None
    return values.reshape(len(rows), width)


def shortest_rows(table: np.ndarray) -> list[str] | None:
    """Each row of a finite (n, m) float table as its numbers' shortest round-trip decimals,
    one space apart: ``repr``'s digits, in orjson's notation (``1e-7`` and ``0.00006103515625``
    where repr writes ``1e-07`` and ``6.103515625e-05``: the same numbers). None for a table
    with a NaN or an infinity, which JSON cannot write."""
    table = np.ascontiguousarray(table, dtype=np.float64)
    if table.ndim != 2 or not len(table) or not table.shape[1]:
        return None
    if not np.isfinite(table).all():
        return None
    text = orjson.dumps(table, option=orjson.OPT_SERIALIZE_NUMPY).decode()
    return text[2:-2].replace(",", " ").split("] [")
