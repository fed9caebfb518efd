"""Reading BVH (Biovision Hierarchy) text into its joints and its MOTION numbers.

This module only understands the file; turning it into a Film on its own Skeleton is
``aohm.io.bvh``. What it accepts (docs/formats.md): ROOT/JOINT nesting, End Site, OFFSET,
CHANNELS with each joint's own order, several ROOTs, tabs, CRLF, blank lines, braces on the
name's line, `Frame Time: .0083333`.

Speed and memory by design: the MOTION block is converted without a Python loop per number,
per piece of a few MB (so temporaries stay small and a progress dialog can move). Each piece
is read first by ``aohm.io.decimals.read_rows`` (three times numpy's C text reader, the same
bits), then, if that refuses it, by ``np.loadtxt``; only a piece both refuse goes the careful way, where
one vectorised pass over its bytes counts the numbers on every line, so a line with too few
or too many numbers, or a word that is no number, is named by its line. The header's
``Frames:`` count is only compared with the lines actually present, never used to allocate,
so a header claiming 10^12 frames costs nothing.
"""

from __future__ import annotations

import io
import re
import warnings
from typing import NoReturn
from dataclasses import dataclass, field

import numpy as np

from aohm.errors import FormatError
from aohm.io import bounds
from aohm.policy import MAX_ANGLE, MAX_COORDINATE, MAX_FPS, MAX_JOINTS, MAX_NESTING_DEPTH, MIN_FPS
from aohm.io.decimals import read_rows
from aohm.io.text import count

#: The six channel names of BVH; matched case-insensitively, stored in this spelling.
CHANNELS = ("Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation")
_CHANNEL = {c.lower(): c for c in CHANNELS}

_MOTION = re.compile(r"^[ \t]*MOTION[ \t]*\r?$", re.M)
_FRAMES = re.compile(r"^\s*Frames\s*:\s*(\S*)\s*$")
_FRAME_TIME = re.compile(r"^\s*Frame\s+Time\s*:\s*(\S*)\s*$")

_WHITESPACE = np.zeros(256, bool)
_WHITESPACE[[9, 10, 11, 12, 13, 32]] = True


@dataclass
class BvhJoint:
    """One ROOT or JOINT block, in file order (which is also the order of its MOTION columns)."""

    name: str
    parent: int  # index into BvhCapture.joints, -1 for a ROOT
    line: int
    offset: np.ndarray | None = None
    channels: tuple[str, ...] = ()
    first_column: int = 0  # where this joint's channels start on a MOTION line
    end_site: np.ndarray | None = None
    end_site_line: int = 0  # the line of the End Site's OFFSET, for messages
    children: list[int] = field(default_factory=list)


@dataclass
class BvhCapture:
    joints: list[BvhJoint]
    frame_time: float
    motion: np.ndarray  # (F, C) the numbers of the MOTION block
    frames_line: int  # line of 'Frames:', for messages
    frame_time_text: str = ""  # as written, to tell 0.033333 (1/30 rounded) from a true 30.0003 fps

    @property
    def channel_count(self) -> int:
        return sum(len(j.channels) for j in self.joints)


class _Words:
    """Words of the hierarchy with their line numbers; names may take the rest of a line."""

    def __init__(self, text: str, path):
        self.path = path
        self.lines = text.splitlines()
        self.n = 0  # 0-based index of the current line
        self.words: list[str] = []
        self.k = 0

    def _fill(self) -> bool:
        while self.k >= len(self.words):
            if self.n >= len(self.lines):
                return False
            self.words = self.lines[self.n].split()
            self.k = 0
            self.n += 1
        return True

    @property
    def line(self) -> int:
        return max(self.n, 1)

    def next(self) -> str | None:
        if not self._fill():
            return None
        w = self.words[self.k]
        self.k += 1
        return w

    def rest_of_line(self) -> list[str]:
        """The remaining words of the current line (a joint name may contain spaces)."""
        out = self.words[self.k :]
        self.k = len(self.words)
        return out

    def expect(self, what: str, after: str) -> str:
        w = self.next()
        if w is None:
            raise FormatError(self.path, self.line, f"the file ends after {after}: expected {what}")
        return w

    def number(self, after: str) -> float:
        w = self.expect("a number", after)
        try:
            v = float(w)
        except ValueError:
            raise FormatError(self.path, self.line, f"{after}: expected a number, found {w!r}") from None
        if not np.isfinite(v):
            raise FormatError(self.path, self.line, f"{after}: {w} is not a finite number")
        return v


def _joint_name(words: _Words, keyword: str) -> tuple[str, bool]:
    """Name after ROOT/JOINT (rest of the line; a trailing '{' opens the block at once)."""
    line = words.line
    rest = words.rest_of_line()
    brace = bool(rest) and rest[-1] == "{"
    if brace:
        rest = rest[:-1]
    elif rest and rest[-1].endswith("{"):
        rest[-1] = rest[-1][:-1]
        brace = True
    if not rest:
        raise FormatError(words.path, line, f"{keyword}: expected a joint name")
    return " ".join(rest), brace


def parse_hierarchy(text: str, path) -> list[BvhJoint]:
    """The joints of a HIERARCHY section (text up to, not including, the MOTION line)."""
    words = _Words(text, path)
    first = words.next()
    if first is None:
        raise FormatError(path, 1, "empty file: expected 'HIERARCHY'")
    if first != "HIERARCHY":
        raise FormatError(path, words.line, f"expected 'HIERARCHY' at the start of a BVH file, found {first[:40]!r}")
    joints: list[BvhJoint] = []
    stack: list[int] = []  # open joint blocks
    column = 0
    while True:
        w = words.next()
        if w is None:
            if stack:
                j = joints[stack[-1]]
                raise FormatError(
                    path,
                    words.line,
                    f"the hierarchy ends inside joint {j.name} (opened on line "
                    f"{j.line}): expected '}}' and then MOTION",
                )
            break
        if w in ("ROOT", "JOINT"):
            if w == "ROOT" and stack:
                raise FormatError(
                    path, words.line, f"ROOT inside joint {joints[stack[-1]].name}: expected '}}' to close it first"
                )
            if w == "JOINT" and not stack:
                raise FormatError(path, words.line, "JOINT outside any ROOT: expected 'ROOT name {'")
            line = words.line
            name, brace = _joint_name(words, w)
            if not brace:
                b = words.expect("'{'", f"{w} {name}")
                if b != "{":
                    raise FormatError(path, words.line, f"{w} {name}: expected '{{', found {b!r}")
            if len(joints) >= MAX_JOINTS:
                raise FormatError(
                    path,
                    line,
                    f"more than {MAX_JOINTS} joints: larger than any figure "
                    f"this program reads (the limit is {MAX_JOINTS})",
                )
            if len(stack) >= MAX_NESTING_DEPTH:
                raise FormatError(
                    path, line, f"joints nested more than {MAX_NESTING_DEPTH} deep (the limit of this program)"
                )
            parent = stack[-1] if stack else -1
            joints.append(BvhJoint(name, parent, line))
            if parent >= 0:
                joints[parent].children.append(len(joints) - 1)
            stack.append(len(joints) - 1)
            continue
        if not stack:
            if w == "}":
                raise FormatError(path, words.line, "'}' without a matching '{'")
            if w == "End":
                raise FormatError(path, words.line, "End Site outside any joint")
            raise FormatError(path, words.line, f"expected ROOT or MOTION, found {w[:40]!r}")
        j = joints[stack[-1]]
        if w == "}":
            if j.offset is None:
                raise FormatError(path, j.line, f"joint {j.name} has no OFFSET")
            stack.pop()
        elif w == "OFFSET":
            if j.offset is not None:
                raise FormatError(path, words.line, f"joint {j.name}: a second OFFSET")
            j.offset = np.array([words.number(f"OFFSET of {j.name}") for _ in range(3)])
        elif w == "CHANNELS":
            if j.channels:
                raise FormatError(path, words.line, f"joint {j.name}: a second CHANNELS line")
            c = words.expect("the number of channels", f"CHANNELS of {j.name}")
            if not (c.isascii() and c.isdigit() and len(c) <= 2 and int(c) <= 6):
                raise FormatError(
                    path, words.line, f"CHANNELS of {j.name}: expected a count from 0 to 6, found {c[:40]!r}"
                )
            names = []
            for _ in range(int(c)):
                ch = words.expect("a channel name", f"CHANNELS of {j.name}")
                if ch.lower() not in _CHANNEL:
                    raise FormatError(
                        path,
                        words.line,
                        f"unknown channel {ch[:40]!r} in joint {j.name} (expected {', '.join(CHANNELS)})",
                    )
                ch = _CHANNEL[ch.lower()]
                if ch in names:
                    raise FormatError(path, words.line, f"joint {j.name}: channel {ch} listed twice")
                names.append(ch)
            j.channels = tuple(names)
            j.first_column = column
            column += len(names)
        elif w == "End":
            site = words.expect("'Site'", "End")
            if site != "Site":
                raise FormatError(path, words.line, f"expected 'End Site', found 'End {site[:40]}'")
            if j.end_site is not None:
                raise FormatError(path, words.line, f"joint {j.name}: a second End Site")
            rest = words.rest_of_line()  # some exporters name the End Site: the name is ignored
            if not (rest and rest[-1] == "{") and words.expect("'{'", "End Site") != "{":
                raise FormatError(path, words.line, "End Site: expected '{'")
            if words.expect("OFFSET", "End Site {") != "OFFSET":
                raise FormatError(path, words.line, f"End Site of {j.name}: expected OFFSET")
            j.end_site = np.array([words.number(f"End Site OFFSET of {j.name}") for _ in range(3)])
            j.end_site_line = words.line
            if words.expect("'}'", "End Site OFFSET") != "}":
                raise FormatError(path, words.line, f"End Site of {j.name}: expected '}}' after its OFFSET")
        else:
            raise FormatError(
                path,
                words.line,
                f"unexpected {w[:40]!r} in joint {j.name} (expected OFFSET, CHANNELS, JOINT, End Site or '}}')",
            )
    if not joints:
        raise FormatError(path, words.line, "no ROOT in the hierarchy")
    return joints


def _line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


def parse_bvh(text: str, path="capture.bvh", progress=None) -> BvhCapture:
    """Parse a whole BVH file; raises FormatError with the line and what was expected."""
    m = _MOTION.search(text)
    joints = parse_hierarchy(text[: m.start()] if m else text, path)
    if m is None:
        raise FormatError(path, text.count("\n") + 1, "the file ends after the hierarchy: expected MOTION")
    if progress:
        progress(0.05)
    columns = sum(len(j.channels) for j in joints)
    if columns == 0:
        raise FormatError(path, joints[0].line, "no joint has CHANNELS: there is no motion to read")

    # 'Frames:' and 'Frame Time:' follow MOTION (blank lines allowed between)
    pos = m.end()  # at the newline that ends the MOTION line
    line_no = _line_of(text, m.start())
    header: list[tuple[int, str]] = []
    while len(header) < 2:
        if pos >= len(text):
            want = "'Frames: N'" if not header else "'Frame Time: seconds'"
            last = header[-1][0] if header else _line_of(text, m.start())
            raise FormatError(path, last, f"the file ends after line {last}: expected {want}")
        pos += 1
        line_no += 1
        nl = text.find("\n", pos)
        nl = len(text) if nl < 0 else nl
        content = text[pos:nl].strip()
        if content:
            header.append((line_no, content))
        pos = nl
    (fl, frames_text), (tl, time_text) = header
    fm = _FRAMES.match(frames_text)
    if not fm:
        raise FormatError(path, fl, f"expected 'Frames: N' after MOTION, found {frames_text[:40]!r}")
    n_frames = count(fm.group(1), path, fl, "Frames")
    tm = _FRAME_TIME.match(time_text)
    if not tm:
        raise FormatError(path, tl, f"expected 'Frame Time: seconds' after Frames, found {time_text[:40]!r}")
    try:
        frame_time = float(tm.group(1))
    except ValueError:
        frame_time = float("nan")
    if not (np.isfinite(frame_time) and 1.0 / MAX_FPS <= frame_time <= 1.0 / MIN_FPS):
        raise FormatError(
            path,
            tl,
            f"Frame Time: expected seconds per frame, from {1.0 / MAX_FPS:g} "
            f"({MAX_FPS:g} fps) to {1.0 / MIN_FPS:g} ({MIN_FPS:g} fps), found {tm.group(1)[:40]!r}",
        )
    motion = _parse_motion(text[pos + 1 :], path, line_no + 1, columns, n_frames, fl, progress, _channel_limits(joints))
    if progress:
        progress(0.6)
    return BvhCapture(joints, frame_time, motion, fl, tm.group(1))


#: The MOTION block is read in pieces of about this many characters (whole lines): the
#: temporaries stay small whatever the file's size, and progress can be reported.
CHUNK = 4 * 1024 * 1024


def _channel_limits(joints: list[BvhJoint]) -> tuple[np.ndarray, list[str]]:
    """Per MOTION column: its limit (the one limit of ``aohm.io.bounds``: ±MAX_COORDINATE cm for
    a position channel, ±MAX_ANGLE degrees for a rotation) and its name for messages."""
    limits, names = [], []
    for j in joints:
        for c in j.channels:
            limits.append(MAX_COORDINATE if c.endswith("position") else MAX_ANGLE)
            names.append(f"{c} of {j.name}")
    return np.array(limits, float), names


def _parse_motion(
    body: str, path, first_line: int, columns: int, n_frames: int, frames_line: int, progress=None, limits=None
) -> np.ndarray:
    pieces: list[np.ndarray] = []
    found = 0  # frame lines so far
    last_frame_line = frames_line
    line_base = 0  # lines of the body before the current piece
    pos, size = 0, len(body)
    while pos < size:
        end = min(pos + CHUNK, size)
        if end < size:  # end the piece after a newline
            nl = body.rfind("\n", pos, end)
            end = nl + 1 if nl >= pos else (body.find("\n", end) + 1 or size)
        piece = body[pos:end]
        lines, values = _parse_piece(piece, path, first_line + line_base, columns, end == size)
        if limits is not None and len(lines):
            _check_limits(values, lines, path, first_line + line_base, *limits)
        if found + len(lines) > n_frames:
            extra = first_line + line_base + int(lines[n_frames - found])
            raise FormatError(
                path, extra, f"more frame lines than the {n_frames} that 'Frames:' (line {frames_line}) announces"
            )
        if len(lines):
            last_frame_line = first_line + line_base + int(lines[-1])
            pieces.append(values)
        found += len(lines)
        line_base += piece.count("\n")
        pos = end
        if progress:
            progress(min(0.6, 0.05 + 0.55 * pos / size))
    if found < n_frames:
        raise FormatError(
            path,
            last_frame_line,
            f"the header says Frames: {n_frames} but the file holds only {found} frame lines (truncated?)",
        )
    return np.concatenate(pieces) if pieces else np.zeros((0, columns))


def _parse_piece(piece: str, path, first_line: int, columns: int, last: bool) -> tuple[np.ndarray, np.ndarray]:
    """(indices of the lines holding a frame, their numbers (n, columns)) of whole lines of text.

    Fast path: ``_read_table`` (orjson, else numpy's C reader ``np.loadtxt``) converts the
    piece and checks that every line has the same count. Anything it refuses goes the careful
    way, which names the line: one pass over the bytes counts the words on every line (a word
    starts where whitespace ends), then ``np.fromstring`` converts them and, failing that, the
    first word that is no number is looked for."""
    values = _read_table(piece)
    if values is not None and values.shape[1] == columns:
        total = piece.count("\n") + (0 if piece.endswith("\n") else 1)
        if total == len(values):  # no blank lines: frame k is line k
            lines = np.arange(len(values))
        else:
            lines = np.flatnonzero(_word_counts(piece) > 0)
        _check_finite(values, lines, path, first_line)
        return lines, values
    try:
        raw = piece.encode("ascii")
    except UnicodeEncodeError as e:
        raise FormatError(
            path,
            first_line + piece.count("\n", 0, e.start),
            "MOTION data: expected numbers, found a non-ASCII character",
        ) from None
    counts = _word_counts(raw)
    filled = counts > 0
    bad = filled & (counts != columns)
    if bad.any():
        k = int(np.argmax(bad))
        truncated = last and (k == len(counts) - 1 or (k == len(counts) - 2 and not filled[-1]))
        raise FormatError(
            path,
            first_line + k,
            f"frame line: expected {columns} numbers (one per channel), "
            f"found {int(counts[k])}" + (" — is the file truncated?" if truncated else ""),
        )
    lines = np.flatnonzero(filled)
    if not len(lines):
        return lines, np.zeros((0, columns))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            values = np.fromstring(piece, sep=" ")
        except (ValueError, DeprecationWarning):
            values = None
    if values is None or values.size != len(lines) * columns:
        _raise_bad_number(piece, path, first_line)
    values = values.reshape(len(lines), columns)
    _check_finite(values, lines, path, first_line)
    return lines, values


def _read_table(piece: str) -> np.ndarray | None:
    """All numbers of a piece as rows, or None if the lines are not all numbers of equal count."""
    if not piece.strip():
        return None
    values = read_rows(piece)
    if values is not None:
        return values
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return np.loadtxt(io.StringIO(piece), dtype=float, comments=None, ndmin=2)
        except (ValueError, Warning):
            return None


def _word_counts(text: str | bytes) -> np.ndarray:
    """Number of whitespace-separated words on every line (ASCII text), vectorised."""
    raw = text.encode("ascii") if isinstance(text, str) else text
    u = np.frombuffer(raw, np.uint8)
    ws = _WHITESPACE[u]
    starts = np.flatnonzero(~ws & np.concatenate(([True], ws[:-1])))
    newlines = np.flatnonzero(u == 10)
    return np.bincount(np.searchsorted(newlines, starts), minlength=len(newlines) + 1)


def _check_finite(values: np.ndarray, lines: np.ndarray, path, first_line: int) -> None:
    finite = np.isfinite(values).all(axis=1)
    if not finite.all():
        k = int(lines[int(np.argmin(finite))])
        raise FormatError(path, first_line + k, "frame line: NaN or infinite value (expected finite numbers)")


def _check_limits(
    values: np.ndarray, lines: np.ndarray, path, first_line: int, limits: np.ndarray, names: list[str]
) -> None:
    far = ~(np.abs(values) <= limits)
    rows = far.any(axis=1)
    if rows.any():
        r = int(np.argmax(rows))
        c = int(np.argmax(far[r]))
        unit = "°" if limits[c] == MAX_ANGLE else ""
        note = bounds.ANGLE_NOTE if limits[c] == MAX_ANGLE else bounds.COORDINATE_NOTE
        raise FormatError(
            path,
            first_line + int(lines[r]),
            f"frame line: {names[c]} {values[r, c]:g}{unit} is beyond ±{limits[c]:g}{unit}, {note}",
        )


def _raise_bad_number(body: str, path, first_line: int) -> NoReturn:
    """The slow path, only for a broken file: find the first word that is not a number."""
    for k, line in enumerate(body.split("\n")):
        for w in line.split():
            try:
                float(w)
            except ValueError:
                raise FormatError(path, first_line + k, f"frame line: expected a number, found {w[:40]!r}") from None
    raise FormatError(path, first_line, "MOTION data: could not read the numbers")
