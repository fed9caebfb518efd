"""The native film format: versioned text, one line per frame (docs/formats.md).

    AOHM-FILM 2
    fps 25
    figure default                      # or a joint.file path relative to the film, or 'embedded'
    joints 18 WAIST UPPERTORSO ...      # the order of the angle columns
    shifts 1 Hips                       # optional (version 2): joints whose offset slides
    frames 2
    K  0 100 0   0 0 0   0 0 0 ...      # key flag (K key, I inbetween), root xyz, θ φ ψ per joint,
                                        # then x y z of each joint named by 'shifts'

Version 2 added the ``shifts`` line and its columns (a capture's position channels below the
root, issue 12); a version-1 film has none and reads as a film whose joints do not slide.

Numbers are written with Python's shortest round-trip repr, so save → load gives arrays
identical bit for bit. An embedded figure sits between 'begin joint.file' / 'end joint.file'
(and optionally 'begin seg.file' / 'end seg.file' and 'begin joint.name' / 'end joint.name')
lines after the header, which makes films of imported captures self-contained.
"""

from __future__ import annotations

import os
import re
import warnings
from pathlib import Path

import numpy as np

from aohm.errors import FormatError
from aohm.io import bounds
from aohm.io.atomic import SaveError, write_atomic
from aohm.io.budgets import MAX_JOINTS
from aohm.io.decimals import read_rows, shortest_rows
from aohm.io.figure import build_skeleton, default_skeleton, load_skeleton
from aohm.io.figure_writer import figure_text, names_text, segment_text
from aohm.io.header import Header
from aohm.io.text import count, fmt_number, read_text
from aohm.model.film import Film
from aohm.model.skeleton import Skeleton

FILM_MAGIC = "AOHM-FILM"
FILM_VERSION = 2


def _shifts_from_1(fields, path):
    """Version 1 → 2: version-1 films had no sliding joints (no 'shifts' line, no columns)."""
    fields.setdefault("shifts", [])
    return fields


#: the header reader: versions 1..FILM_VERSION read, one upgrade step per older version (io/header.py)
FILM_HEADER = Header(FILM_MAGIC, FILM_VERSION, "film format", upgrades=(_shifts_from_1,))
HEADER_KEYS = ("fps", "figure", "joints", "frames")
#: header lines a file may leave out, by the version that introduced them
OPTIONAL_KEYS = {"shifts": 2}
BLOCKS = ("joint.file", "seg.file", "joint.name")
_fmt = fmt_number
_POINT_ZERO = re.compile(r"\.0(?=[ \n]|\Z)")  # '6.0' → '6' as fmt_number writes it


def film_text(film: Film, embed: str | None = None, seg_text: str | None = None,
              figure_ref: str | None = None, name_text: str | None = None, comment: str | None = None) -> str:
    """Text of a film. ``embed`` is the joint.file text to embed (figure 'embedded', with the
    seg.file and joint.name texts if given); otherwise the header names ``figure_ref``
    (default: the film's own figure reference). ``comment``: lines written as '# ' comments
    after the first line (a recovery file says there what it recovers)."""
    sk = film.skeleton
    figure = "embedded" if embed is not None else (figure_ref or film.figure)
    notes = [f"# {line}" for line in comment.splitlines()] if comment else []
    out = [f"{FILM_MAGIC} {FILM_VERSION}", *notes, f"fps {_fmt(film.fps)}", f"figure {figure}",
           f"joints {len(sk)} {' '.join(sk.names)}"]
    moving = np.flatnonzero(sk.translating)
    if len(moving):
        out.append(f"shifts {len(moving)} {' '.join(sk.names[m] for m in moving)}")
    out.append(f"frames {len(film)}")
    if embed is not None:
        out += ["begin joint.file", embed.rstrip("\n"), "end joint.file"]
        if seg_text is not None:
            out += ["begin seg.file", seg_text.rstrip("\n"), "end seg.file"]
        if name_text is not None:
            out += ["begin joint.name", name_text.rstrip("\n"), "end joint.name"]
    out.append("# flag  root x y z  then θ φ ψ (degrees) per joint in the order above"
               + ("; then x y z (cm) per sliding joint in the 'shifts' order" if len(moving) else ""))
    parts = [film.roots, film.angles.reshape(len(film), 3 * len(sk))]
    if len(moving):
        shifts = film.shifts if film.shifts is not None else np.zeros(film.angles.shape)
        parts.append(shifts[:, moving].reshape(len(film), 3 * len(moving)))
    flat = np.concatenate(parts, axis=1)
    out.append(_POINT_ZERO.sub("", _frame_lines(film.keys, flat)))   # fmt_number's '.0' rule, once
    return "\n".join(out).rstrip("\n") + "\n"


def _frame_lines(keys, flat: np.ndarray) -> str:
    """The frame lines: a flag and each number's shortest round-trip decimal
    (``aohm.io.decimals.shortest_rows``: a 10 000-frame film's lines took 0.35 s of ``repr``,
    so a save or an autosave of a long capture held the window; repr stays for a film with a
    NaN or an infinity, which the writer refuses)."""
    flags = ["K " if key else "I " for key in keys.tolist()]
    rows = shortest_rows(flat)
    if rows is None:
        rows = [" ".join(map(repr, row)) for row in flat.tolist()]
    return "\n".join([f + row for f, row in zip(flags, rows)])


_UNNAMEABLE = re.compile(r"[\s#]")


def save_film(film: Film, path, embed: str | None = None, seg_text: str | None = None,
              progress=None, comment: str | None = None) -> None:
    """Save atomically, naming the figure so the new file finds it wherever it is written.

    The built-in figure is named 'default'; a figure file on disk is named by its path relative
    to the new film's folder; any other figure (an imported capture, an embedded figure, one
    whose file is gone, one whose path holds a space or '#', which the header line cannot
    carry) is embedded with its segment boxes and display names, so the film stands on its own.
    ``progress`` is accepted for the registry's sake (a film saves in one go).
    """
    ref = film.figure
    if embed is None and ref != "default":
        fig = Path(ref)
        if ref != "embedded" and fig.is_absolute() and fig.is_file():
            try:
                ref = os.path.relpath(fig, Path(path).resolve().parent)
            except ValueError:  # another drive: keep it absolute
                ref = str(fig)
            if _UNNAMEABLE.search(ref):
                embed = ""
        else:
            embed = ""
    problem = bounds.film_problem(film)   # never write what the reader refuses (io/bounds.py)
    if problem:
        raise SaveError(f"{path}: not saved: {problem}")
    name_text = None
    if embed is not None:
        embed = embed or figure_text(film.skeleton)
        seg_text = seg_text if seg_text is not None else segment_text(film.skeleton)
        name_text = names_text(film.skeleton)
    write_atomic(path, film_text(film, embed, seg_text, figure_ref=ref, name_text=name_text, comment=comment))


def _resolve_figure(ref: str, film_path: Path, line: int) -> tuple[Skeleton, str]:
    """The figure a film names, and the reference to keep: 'default' or an absolute path."""
    if ref == "default":
        return default_skeleton(), "default"
    p = Path(ref)
    if not p.is_absolute():
        p = Path(film_path).parent / p
    try:
        found = p.exists()
    except OSError as e:  # a name too long for the file system, ...
        raise FormatError(film_path, line, f"figure file {ref[:80]}{'…' if len(ref) > 80 else ''}: "
                                           f"{e.strerror or e}") from None
    if not found:
        raise FormatError(film_path, line, f"figure file {ref} not found (looked for {p})")
    return load_skeleton(p), str(p.resolve())


def parse_film(text: str, path="film") -> Film:
    path = Path(path)
    lines = text.splitlines()
    header: dict[str, tuple[int, list[str]]] = {}
    i = 0
    n_lines = len(lines)

    def next_content(i):
        while i < n_lines and not lines[i].split("#", 1)[0].strip():
            i += 1
        return i

    i = next_content(i)
    version = FILM_HEADER.check((i + 1, lines[i].split("#", 1)[0].split()) if i < n_lines else None, path)
    i += 1
    blocks: dict[str, tuple[int, str]] = {}
    while True:
        i = next_content(i)
        if i >= n_lines:
            break
        words = lines[i].split("#", 1)[0].split()
        if words[0] in HEADER_KEYS or OPTIONAL_KEYS.get(words[0], 1 << 30) <= version:
            if words[0] in header:
                raise FormatError(path, i + 1, f"{words[0]!r} given twice in the header")
            header[words[0]] = (i + 1, words[1:])
            i += 1
        elif words[0] == "begin" and len(words) == 2 and words[1] in BLOCKS:
            start = i + 1
            j = i + 1
            while j < n_lines and lines[j].strip() != f"end {words[1]}":
                j += 1
            if j >= n_lines:
                raise FormatError(path, start, f"'begin {words[1]}' without 'end {words[1]}'")
            if words[1] in blocks:
                raise FormatError(path, start, f"a second 'begin {words[1]}' block")
            blocks[words[1]] = (start + 1, "\n".join(lines[start:j]))
            i = j + 1
        else:
            break
    for key in HEADER_KEYS:
        if key not in header:
            raise FormatError(path, i + 1 if i < n_lines else n_lines, f"header line {key!r} missing")

    ln, w = header["fps"]
    try:
        fps = float(w[0]) if len(w) == 1 else float("nan")
    except ValueError:
        fps = float("nan")
    if not bounds.fps_ok(fps):
        raise FormatError(path, ln, f"fps: expected one number, {bounds.FPS_RANGE}")

    ln, w = header["figure"]
    if len(w) != 1:
        raise FormatError(path, ln, "figure: expected 'default', 'embedded' or a joint.file path")
    if w[0] == "embedded":
        if "joint.file" not in blocks:
            raise FormatError(path, ln, "figure is 'embedded' but no 'begin joint.file' block follows")
        jl, jt = blocks["joint.file"]
        seg = blocks.get("seg.file")
        nam = blocks.get("joint.name")
        skeleton = build_skeleton(jt, path, seg[1] if seg else None, path, nam[1] if nam else None, path,
                                  first_line=jl, seg_first_line=seg[0] if seg else 1,
                                  name_first_line=nam[0] if nam else 1)
        figure_ref = "embedded"
    else:
        skeleton, figure_ref = _resolve_figure(w[0], path, ln)

    ln, w = header["joints"]
    if not w:
        raise FormatError(path, ln, "joints: expected a count followed by that many joint names")
    if count(w[0], path, ln, "joints", MAX_JOINTS) != len(w) - 1:
        raise FormatError(path, ln, "joints: expected a count followed by that many joint names")
    names = w[1:]
    if list(names) != list(skeleton.names):
        if sorted(names) != sorted(skeleton.names):
            missing = set(skeleton.names) - set(names)
            extra = set(names) - set(skeleton.names)
            raise FormatError(path, ln, f"joints do not match the figure (missing {sorted(missing)}, "
                                        f"unknown {sorted(extra)})")
    order = np.array([names.index(n) for n in skeleton.names])

    fields = {}
    if "shifts" in header:
        fields["shifts"] = _shift_names(header["shifts"], skeleton, path)
    shift_names = FILM_HEADER.upgrade(fields, version, path).get("shifts", [])

    ln, w = header["frames"]
    if len(w) != 1 or not (w[0].isascii() and w[0].isdigit()):
        raise FormatError(path, ln, "frames: expected the number of frames")
    n_frames = count(w[0], path, ln, "frames")
    remaining = n_lines - i
    if n_frames > remaining:  # checked before any allocation: a header cannot claim 10^12 frames
        raise FormatError(path, ln, f"frames: the header claims {n_frames} frames but only {remaining} lines follow")

    width = 1 + 3 + 3 * len(names) + 3 * len(shift_names)
    data = _fast_frames(lines, i, n_frames, width)
    limits = bounds.film_columns(len(names), len(shift_names))   # one limit for every reader (io/bounds.py)
    if data is not None:
        flags_arr, data = data
        bounds.check_frame_table(data, limits, path, lambda k: bounds.nth_filled_line(lines, i, k))
        return _film(skeleton, data, flags_arr, n_frames, names, order, fps, figure_ref, shift_names)
    flags: list[str] = []
    rows: list[list[str]] = []
    line_no: list[int] = []
    for k in range(i, n_lines):
        body = lines[k].split("#", 1)[0].split()
        if not body:
            continue
        if len(body) != width:
            raise FormatError(path, k + 1, f"frame line: expected a flag and {width - 1} numbers, found {len(body)} fields")
        if body[0] not in ("K", "I"):
            raise FormatError(path, k + 1, f"frame line: flag must be K (key-frame) or I (inbetween), found {body[0]!r}")
        flags.append(body[0])
        rows.append(body[1:])
        line_no.append(k + 1)
    if len(rows) != n_frames:
        raise FormatError(path, line_no[-1] if line_no else n_lines,
                          f"the header says {n_frames} frames but the file holds {len(rows)}")
    try:
        data = np.array(rows, dtype=float).reshape(n_frames, width - 1)
    except ValueError:
        for r, ln in zip(rows, line_no):
            for word in r:
                try:
                    float(word)
                except ValueError:
                    raise FormatError(path, ln, f"frame line: expected a number, found {word!r}") from None
        raise
    bad = ~np.isfinite(data).all(axis=1)
    if bad.any():
        raise FormatError(path, line_no[int(np.argmax(bad))], "frame line: NaN or infinite value")
    bounds.check_frame_table(data, limits, path, lambda k: line_no[k])
    return _film(skeleton, data, np.array([f == "K" for f in flags], bool), n_frames, names, order, fps,
                 figure_ref, shift_names)


def _shift_names(entry, skeleton: Skeleton, path) -> list[str]:
    """The joints a 'shifts' line names: each once, each a joint of the figure that slides."""
    ln, w = entry
    if not w or count(w[0], path, ln, "shifts", MAX_JOINTS) != len(w) - 1:
        raise FormatError(path, ln, "shifts: expected a count followed by that many joint names")
    names = w[1:]
    for n in names:
        if n not in skeleton.index:
            raise FormatError(path, ln, f"shifts: {n!r} is not a joint of the figure")
        if not skeleton.translating[skeleton.index[n]]:
            raise FormatError(path, ln, f"shifts: joint {n} does not slide (its motion has no 'translation')")
    if len(set(names)) != len(names):
        raise FormatError(path, ln, "shifts: a joint is named twice")
    return names


def _film(skeleton, data, keys, n_frames, names, order, fps, figure_ref, shift_names=()) -> Film:
    roots = data[:, :3]
    j = len(names)
    angles = data[:, 3:3 + 3 * j].reshape(n_frames, j, 3)[:, order]
    shifts = None
    if len(shift_names):
        shifts = np.zeros((n_frames, len(skeleton), 3))
        cols = np.array([skeleton.index[n] for n in shift_names])
        shifts[:, cols] = data[:, 3 + 3 * j:].reshape(n_frames, len(shift_names), 3)
    return Film(skeleton, roots, angles, keys, fps=fps, figure=figure_ref, shifts=shifts)


def _fast_frames(lines, start, n_frames, width):
    """The frame lines read in bulk (flags, (N, width-1) numbers), or None when they hold
    anything unusual (comments, a wrong count, a bad word, NaN): the line-by-line reader then
    finds and names the line. Numbers parse with a correctly rounded reader (orjson's, else
    numpy's), so the arrays are the same as float() gives."""
    rows = [ln.lstrip() for ln in lines[start:] if ln and not ln.isspace()]
    if len(rows) != n_frames or not n_frames:
        return None
    flags = [ln[:2] for ln in rows]
    if not set(flags) <= {"K ", "I ", "K\t", "I\t"}:
        return None
    keys = np.array([f[0] == "K" for f in flags], bool)
    numbers = "\n".join([ln[2:] for ln in rows])
    if "#" in numbers or not numbers.isascii():
        return None
    data = read_rows(numbers)       # the fast exact reader; what it refuses, numpy's reader next
    if data is not None:
        ok = data.shape == (n_frames, width - 1) and np.isfinite(data).all()
        return (keys, data) if ok else None
    # the flag becomes 'nan': every line must then give width numbers, NaN exactly first
    text = "\n".join(["nan" + ln[1:] for ln in rows])
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # 'string or file could not be read to its end'
            data = np.fromstring(text, dtype=float, sep=" ")
    except (ValueError, DeprecationWarning):
        return None
    if data.size != n_frames * width:
        return None
    data = data.reshape(n_frames, width)
    if not (np.isnan(data[:, 0]).all() and np.isfinite(data[:, 1:]).all()):
        return None
    return keys, data[:, 1:]


def load_film(path, progress=None) -> Film:
    """A .film file. ``progress`` is accepted for the registry's sake (a film reads in one go)."""
    return parse_film(read_text(path, header=FILM_HEADER), path)   # the header looked at first (issue 27)
