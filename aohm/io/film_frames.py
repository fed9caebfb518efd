"""The film's frame lines (docs/formats.md, "Films"): one line per frame, a flag (K a whole
key, I an inbetween evaluated from the keys, B a baked inbetween), then the root's x y z, θ φ ψ
per joint and x y z per sliding joint. Written by ``fmt_number``'s rule, the whole table at
once (``aohm.io.text.fmt_lines``); read by one reader, in bulk and correctly rounded, which
names the line of anything it refuses."""

from __future__ import annotations

import math
import warnings

import numpy as np

from aohm.errors import FormatError
from aohm.io.decimals import read_rows
from aohm.io.text import content, fmt_lines
from aohm.model.film import Film

FLAGS = {"K": "key", "I": "inbetween", "B": "baked inbetween"}


def frame_lines(film: Film, flat: np.ndarray) -> str:
    """The frame lines: a flag and each number as ``fmt_number`` writes it (``fmt_lines``, the
    whole table at once)."""
    return fmt_lines(flat, np.where(film.keys, "K ", np.where(film.baked, "B ", "I ")).tolist())


def read_frames(lines, start: int, n_frames: int, width: int, allowed, path):
    """The frame lines from ``lines[start]`` on: (flags (N,), numbers (N, width - 1), line
    numbers (N,)), or a FormatError naming the first line that is wrong.

    Comments and blank lines go by the one comment rule (``aohm.io.text.content``). The
    numbers are converted in bulk, correctly rounded, so the arrays are the same as ``float``
    gives: by ``aohm.io.decimals.read_rows`` (orjson's reader), else (a '-0', a '+1', a tab) by
    numpy's; only text that both refuse is read line by line, to name the line."""
    at, bodies = [], []
    for k in range(start, len(lines)):
        body = content(lines[k])
        if body:
            at.append(k + 1)
            bodies.append(body)
    line_no = np.array(at, int)
    if len(bodies) != n_frames:
        raise FormatError(
            path, at[-1] if at else len(lines), f"the header says {n_frames} frames but the file holds {len(bodies)}"
        )
    flags = [b[0] for b in bodies]
    data = None
    if n_frames and {b[:2] for b in bodies} <= {f + sep for f in allowed for sep in " \t"}:
        numbers = "\n".join([b[2:] for b in bodies])  # a flag is one letter, then whitespace
        data = read_rows(numbers) if numbers.isascii() else None
        if data is None:
            data = _numpy_rows(numbers)
        if data is not None and not (data.shape == (n_frames, width - 1) and np.isfinite(data).all()):
            data = None
    if data is None:
        data = _frames_line_by_line(bodies, at, width, allowed, path)
    return np.array(flags), data.reshape(n_frames, width - 1), line_no


def _numpy_rows(numbers: str):
    """The numbers in one flat array by numpy's C reader, or None where it refuses them."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # 'string or file could not be read to its end'
            values = np.fromstring(numbers, dtype=float, sep=" ")
    except (ValueError, DeprecationWarning):
        return None
    rows = numbers.count("\n") + 1
    return values.reshape(rows, -1) if values.size % rows == 0 else None


def _frames_line_by_line(bodies, at, width: int, allowed, path) -> np.ndarray:
    """The frame lines one by one: the first line with a wrong count, flag, word or value is
    named; the numbers as ``float`` reads them."""
    rows = []
    for body, ln in zip(bodies, at):
        words = body.split()
        if len(words) != width:
            raise FormatError(
                path, ln, f"frame line: expected a flag and {width - 1} numbers, found {len(words)} fields"
            )
        if words[0] not in allowed:
            said = " or ".join(f"{f} ({FLAGS[f]})" for f in allowed)
            raise FormatError(path, ln, f"frame line: flag must be {said}, found {words[0]!r}")
        try:
            row = [float(w) for w in words[1:]]
        except ValueError:
            bad = next(w for w in words[1:] if not _is_float(w))
            raise FormatError(path, ln, f"frame line: expected a number, found {bad!r}") from None
        if not all(map(math.isfinite, row)):
            raise FormatError(path, ln, "frame line: NaN or infinite value")
        rows.append(row)
    return np.array(rows, float).reshape(len(rows), width - 1)


def _is_float(word: str) -> bool:
    try:
        float(word)
    except ValueError:
        return False
    return True
