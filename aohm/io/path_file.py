"""The joint path file: control points and tangents for Hermite paths (docs/formats.md).

    AOHM-PATH 1
    # the left ankle steps between key-frame 1 and the next key-frame
    path LANKLE from 1
        start  tangent   0 40 60          # x'(0) at the first key, cm per segment
        point  9 14 25   tangent 0 0 60   # a control point and its tangent (any number, in order)
        end    tangent   0 -40 60         # x'(1) at the next key
    path RWRIST from 11
        ...

The joint's positions in the two key-frames are the first and last control points (thesis
section 3.2.3), so they are not written. ``from`` is the frame number of the key-frame where
the path starts, in the film being interpolated; an optional ``to N`` names the next key-frame
as a check. Positions are world centimetres; a tangent is the derivative with respect to the
segment parameter t ∈ [0, 1] (eqs. 10–13).

The file reads into :class:`PathText` records (what the file says, checked); the inbetweener's
``aohm.interp.paths.JointPath`` is made of them (``JointPath(**record.fields())``), so this
module needs nothing above the model. Writing takes JointPaths or PathTexts alike (joint,
start, points, tangents, end).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from aohm.errors import FormatError
from aohm.io.atomic import write_atomic
from aohm.io import bounds
from aohm.io.header import Header
from aohm.io.text import content_lines, is_count, number, read_text

PATH_MAGIC = "AOHM-PATH"
PATH_VERSION = 1
PATH_HEADER = Header(PATH_MAGIC, PATH_VERSION, "path file")


@dataclass(frozen=True)
class PathText:
    """One 'path JOINT from A [to B]' block: the path of ``joint`` from key-frame ``start``;
    ``points`` (N, 3) world cm, ``tangents`` (N + 2, 3) at the start key, each point and the end
    key; ``end`` the optional check of the next key-frame; ``line`` where the block starts."""

    joint: str
    start: int
    points: np.ndarray
    tangents: np.ndarray
    end: int | None
    line: int

    def fields(self) -> dict:
        """The arguments of ``aohm.interp.paths.JointPath``."""
        return {
            "joint": self.joint,
            "start": self.start,
            "points": self.points,
            "tangents": self.tangents,
            "end": self.end,
        }


def _frame(word, path, line, what) -> int:
    # digits 0-9 only ('²' passes str.isdigit but not int) and short enough for int()
    if not is_count(word) or int(word) < 1:
        raise FormatError(path, line, f"{what}: expected a frame number (1, 2, ...), found {word[:40]!r}")
    return int(word)


def _vector(words, path, line, what):
    if len(words) != 3:
        raise FormatError(path, line, f"{what}: expected 3 numbers (x y z), found {len(words)}")
    v = [number(w, path, line, what) for w in words]
    bounds.check_coordinates(v, path, line, what)  # the one limit (io/bounds.py): Hermite sums of bigger ones overflow
    return v


def parse_paths(text: str, path="path file", skeleton=None) -> dict[str, list[PathText]]:
    """{joint: [PathText, ...]} from the text of a path file; joints checked against ``skeleton``."""
    lines = list(content_lines(text))
    PATH_HEADER.check_lines(lines, path)  # version 1 is the only one: nothing to upgrade
    out: dict[str, list[PathText]] = {}
    # the open block: name, start, to, first line, start tangent, points, tangents, end tangent
    current: list[Any] | None = None

    def close():
        if current is None:
            return
        name, start, to, first_line, start_t, points, tangents, end_t = current
        if start_t is None:
            raise FormatError(path, first_line, f"path {name} from {start}: no 'start tangent' line")
        if end_t is None:
            raise FormatError(path, first_line, f"path {name} from {start}: no 'end tangent' line")
        # the counts match by construction, and number() let nothing but finite numbers in
        out.setdefault(name, []).append(
            PathText(
                name,
                start,
                np.array(points, float).reshape(-1, 3),
                np.array([start_t, *tangents, end_t], float),
                to,
                first_line,
            )
        )

    for ln, words in lines[1:]:
        head = words[0]
        if head == "path":
            close()
            if len(words) not in (4, 6) or words[2] != "from" or (len(words) == 6 and words[4] != "to"):
                raise FormatError(path, ln, "expected 'path JOINT from FRAME' (optionally 'to FRAME')")
            name = words[1]
            if skeleton is not None and name not in skeleton.index:
                raise FormatError(path, ln, f"unknown joint {name!r} (the figure has {', '.join(skeleton.names)})")
            start = _frame(words[3], path, ln, "from")
            to = _frame(words[5], path, ln, "to") if len(words) == 6 else None
            if to is not None and to <= start:
                raise FormatError(path, ln, f"path {name}: 'to {to}' must come after 'from {start}'")
            current = [name, start, to, ln, None, [], [], None]
        elif current is None:
            raise FormatError(path, ln, f"{head!r} before any 'path JOINT from FRAME' line")
        elif head in ("start", "end"):
            if len(words) != 5 or words[1] != "tangent":
                raise FormatError(path, ln, f"expected '{head} tangent DX DY DZ'")
            slot = 4 if head == "start" else 7
            if current[slot] is not None:
                raise FormatError(path, ln, f"'{head} tangent' given twice for path {current[0]}")
            if head == "start" and current[5]:
                raise FormatError(path, ln, "'start tangent' must come before the control points")
            current[slot] = _vector(words[2:], path, ln, f"{head} tangent")
        elif head == "point":
            if len(words) != 8 or words[4] != "tangent":
                raise FormatError(path, ln, "expected 'point X Y Z tangent DX DY DZ'")
            if current[7] is not None:
                raise FormatError(path, ln, "control points must come before the 'end tangent' line")
            current[5].append(_vector(words[1:4], path, ln, "point"))
            current[6].append(_vector(words[5:8], path, ln, "tangent"))
        else:
            raise FormatError(path, ln, f"unknown line {head!r}: expected path, start, point or end")
    close()
    if not out:
        raise FormatError(path, lines[-1][0], "no 'path JOINT from FRAME' in the file")
    return out


def load_paths(path, skeleton=None, progress=None) -> dict[str, list[PathText]]:
    """A path file read (``progress`` accepted for the registry's sake: it reads in one go)."""
    return parse_paths(read_text(path, header=PATH_HEADER), path, skeleton)


def _fmt(v) -> str:
    return " ".join(repr(float(x)).removesuffix(".0") for x in v)


def paths_text(paths: dict) -> str:
    """Text of {joint: path or [path, ...]}, each path a JointPath or a PathText."""
    out = [PATH_HEADER.line]
    for name, items in paths.items():
        for jp in [items] if hasattr(items, "tangents") else items:
            out.append(f"path {name} from {jp.start}" + (f" to {jp.end}" if jp.end is not None else ""))
            out.append(f"    start  tangent {_fmt(jp.tangents[0])}")
            for p, t in zip(jp.points, jp.tangents[1:-1]):
                out.append(f"    point  {_fmt(p)}  tangent {_fmt(t)}")
            out.append(f"    end    tangent {_fmt(jp.tangents[-1])}")
    return "\n".join(out) + "\n"


def save_paths(paths, path, progress=None) -> list[str]:
    """Write the paths atomically; nothing is dropped."""
    write_atomic(path, paths_text(paths))
    return []
