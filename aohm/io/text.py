"""Shared pieces of the text formats: comment stripping, number parsing with line numbers, and
the shortest round-trip number formatting every writer uses."""

from __future__ import annotations

import math
import os
import stat

import numpy as np

from aohm.errors import FormatError
from aohm.io.decimals import shortest_rows
from aohm.policy import MAX_COUNT_DIGITS, MAX_FILE_BYTES, NO_SUCH_FILE

_READ_PIECE = 1 << 20


def read_bytes(path, limit: int = MAX_FILE_BYTES, special: bool = False, first=None) -> bytes:
    """The bytes of a file, counted while reading: more than ``limit`` is refused however the
    file reports its size (``stat`` says 0 for /dev/zero and for a pipe), and a regular file
    whose size is already more is refused before a byte is read.

    ``first``: a check of the first piece read (up to 1 MB), called before the rest is read, so
    a 2 GB file of binary data is refused after reading 1 MB, not 2 GB.

    Only regular files are read unless ``special`` (a device or a FIFO never ends or blocks
    forever); the file is opened non-blocking, so a FIFO put in place after the check cannot
    hang the open, and checked again on the open descriptor.
    """
    try:
        st = os.stat(path)
        if not special and not stat.S_ISREG(st.st_mode):
            raise FormatError(path, None, f"not a regular file ({_kind(st.st_mode)}); only files on disk are read")
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:  # the one wording for a missing file, as the CLI and the editor say it
        raise FormatError(path, None, NO_SUCH_FILE) from None
    except OSError as e:
        raise FormatError(path, None, f"cannot read: {e.strerror or e}") from None
    try:
        st = os.fstat(fd)
        if not special and not stat.S_ISREG(st.st_mode):
            raise FormatError(path, None, "not a regular file; only files on disk are read")
        if stat.S_ISREG(st.st_mode) and st.st_size > limit:
            raise _too_big(path, limit)
        pieces, total = [], 0
        while True:
            piece = os.read(fd, min(_READ_PIECE, limit + 1 - total))
            if not piece:
                break
            total += len(piece)
            pieces.append(piece)
            if total > limit:
                raise _too_big(path, limit)
            if first is not None and len(pieces) == 1:
                first(piece)
    except BlockingIOError:
        raise FormatError(path, None, "cannot read: nothing to read yet (a pipe without a writer?)") from None
    except OSError as e:
        raise FormatError(path, None, f"cannot read: {e.strerror or e}") from None
    finally:
        os.close(fd)
    return b"".join(pieces)


def _too_big(path, limit: int) -> FormatError:
    return FormatError(
        path,
        None,
        f"more than {limit} bytes: larger than any file of this kind this program reads (the limit is {limit} bytes)",
    )


def _kind(mode: int) -> str:
    for test, name in (
        (stat.S_ISDIR, "a folder"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return name
    return "not a plain file"


def read_text(path, limit: int = MAX_FILE_BYTES, special: bool = False, header=None) -> str:
    """A UTF-8 text file (see :func:`read_bytes` for the byte budget and regular files); binary
    data in its first 64 KB is refused before the rest is read, and so is a first line that is
    not ``header``'s (an ``aohm.io.header.Header``), when the first piece holds that line."""

    def first(head: bytes) -> None:
        check_text_head(head, path)
        if header is not None:
            whole = head[: head.rfind(b"\n") + 1].decode("utf-8", "replace")  # complete lines only
            line = next(iter(content_lines(whole)), None)
            if line is not None:
                header.check(line, path)

    return decode_text(read_bytes(path, limit, special, first=first), path)


def check_text_head(data: bytes, path) -> None:
    """A FormatError if the first bytes of a file hold binary data (a NUL in the first 64 KB)."""
    if b"\x00" in data[:65536]:
        raise FormatError(path, 1, "binary data where text was expected")


def decode_text(data: bytes, path) -> str:
    """Bytes of a text file as str: binary data and bad UTF-8 are FormatErrors with the line."""
    check_text_head(data, path)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise FormatError(path, line, "not UTF-8 text") from None


def content(raw: str) -> str:
    """A line's content: what is before its '#' (the comment), without the whitespace around
    it. The one comment rule of every text format."""
    return raw.split("#", 1)[0].strip()


def content_lines(text, first_line: int = 1):
    """Yield (line number, words) for every line with content; '#' starts a comment. ``text``
    is a file's text or its lines (a list, as ``str.splitlines`` gives them)."""
    for n, raw in enumerate(text.splitlines() if isinstance(text, str) else text, start=first_line):
        body = content(raw)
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
    which ``int`` refuses), short enough to convert: Python refuses ints of more than 4300
    digits, and no count this program reads needs more than MAX_COUNT_DIGITS."""
    return word.isascii() and word.isdigit() and len(word.lstrip("0")) <= MAX_COUNT_DIGITS


def count(word: str, path, line: int | None, what: str, limit: int | None = None, least: int = 0) -> int:
    """A count (0-9 digits only) no bigger than ``limit``; a FormatError naming ``what`` otherwise."""
    if not (word.isascii() and word.isdigit()):
        raise FormatError(path, line, f"{what}: expected a whole number, found {word[:40]!r}")
    if len(word.lstrip("0")) > MAX_COUNT_DIGITS:
        raise FormatError(
            path, line, f"{what}: {word[:20]}… has {len(word)} digits, far more than any count this program reads"
        )
    n = int(word)
    if n < least:
        raise FormatError(path, line, f"{what}: expected at least {least}, found {n}")
    if limit is not None and n > limit:
        raise FormatError(path, line, f"{what}: {n} is more than the {limit} allowed")
    return n


def fmt_number(x: float, signed_zero: bool = True) -> str:
    """Python's shortest round-trip repr, without a trailing '.0': text → float gives the same
    float bit for bit. ``signed_zero=False`` writes -0.0 as '0'. :func:`fmt_lines` writes a
    table the same way."""
    r = repr(float(x))
    if r.endswith(".0"):
        r = r[:-2]
    return "0" if r == "-0" and not signed_zero else r


def fmt_lines(table, prefixes=None) -> str:
    """The rows of an (n, m) table as lines of its numbers written by :func:`fmt_number`'s rule
    (the shortest round-trip decimal, no trailing '.0'), one space apart, each after its
    ``prefixes`` entry if given (words with no number in them: a film's frame flag). A finite
    table goes through ``aohm.io.decimals.shortest_rows`` (a 10 000-frame film's lines took
    0.35 s of ``repr``), whose digits are repr's, in orjson's exponent notation ('1e-7' for
    repr's '1e-07': the same number); a table with a NaN or an infinity, which it cannot
    write, number by number."""
    rows = shortest_rows(table)
    cut = rows is not None
    if rows is None:
        rows = [" ".join(map(fmt_number, row)) for row in np.asarray(table, float).tolist()]
    text = "\n".join(rows if prefixes is None else [p + r for p, r in zip(prefixes, rows)])
    if cut:  # a number that ends in '.0' ends before a space or a line's end: cut the '.0' there
        text = (text + "\n").replace(".0 ", " ").replace(".0\n", "\n")[:-1]
    return text
