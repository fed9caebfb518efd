"""Shared pieces of the text formats: comment stripping, number parsing with line numbers, and
the shortest round-trip number formatting every writer uses."""

from __future__ import annotations

import math
from pathlib import Path

from aohm.errors import FormatError

#: Bigger files than this are refused before reading (bounded memory for any input).
MAX_FILE_BYTES = 2 * 1024**3


def read_text(path) -> str:
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as e:
        raise FormatError(path, None, f"cannot read: {e.strerror or e}") from None
    if size > MAX_FILE_BYTES:
        raise FormatError(path, None, f"file of {size} bytes is larger than any figure or film this program reads")
    try:
        data = p.read_bytes()
    except OSError as e:
        raise FormatError(path, None, f"cannot read: {e.strerror or e}") from None
    if b"\x00" in data[:65536]:
        raise FormatError(path, 1, "binary data where text was expected")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise FormatError(path, line, "not UTF-8 text") from None


def content_lines(text: str, first_line: int = 1):
    """Yield (line number, words) for every line with content; '#' starts a comment."""
    for n, raw in enumerate(text.splitlines(), start=first_line):
        body = raw.split("#", 1)[0].strip()
        if body:
            yield n, body.split()


def number(word: str, path, line: int, what: str) -> float:
    try:
        v = float(word)
    except ValueError:
        raise FormatError(path, line, f"{what}: expected a number, found {word!r}") from None
    if not math.isfinite(v):
        raise FormatError(path, line, f"{what}: {word} is not a finite number")
    return v


def numbers(words, count: int | None, path, line: int, what: str) -> list[float]:
    if count is not None and len(words) != count:
        raise FormatError(path, line, f"{what}: expected {count} numbers, found {len(words)}")
    return [number(w, path, line, what) for w in words]


def is_count(word: str) -> bool:
    """A whole number written with the digits 0-9 only (``str.isdigit`` also accepts '²',
    which ``int`` refuses)."""
    return word.isascii() and word.isdigit()


def fmt_number(x: float, signed_zero: bool = True) -> str:
    """Python's shortest round-trip repr, without a trailing '.0': text → float gives the same
    float bit for bit. ``signed_zero=False`` writes -0.0 as '0'."""
    r = repr(float(x))
    if r.endswith(".0"):
        r = r[:-2]
    return "0" if r == "-0" and not signed_zero else r
