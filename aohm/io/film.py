"""The native film format: versioned text, one line per frame (docs/formats.md).

    AOHM-FILM 3
    # a note (a recovery file says here what it recovers)
    fps 25
    figure default                      # or a joint.file path relative to the film, or 'embedded'
    joints 18 WAIST UPPERTORSO ...      # the order of the angle columns
    shifts 1 Hips                       # optional: joints whose offset slides
    inbetweening stage2 on contact 1 floor 0 clamp on    # optional: the inbetweener's settings
    inbetweener 1                       # which inbetweener evaluated the I frames
    begin joint-keys                    # optional: joints keyed on their own timing
    RELBOW 12 18 24                     #   a joint and the frames of its own keys
    end joint-keys
    begin gaps                          # optional: the keys whose settings are not the default
    12 mode spline tension 0 continuity 0 bias 0 ease 0 0 tangent flat   # at key 12, the gap it starts
    17 mode spline tension 0 continuity 0 bias 0 ease 0 0 flight on   # the gap is in the air
    end gaps
    begin layer arms                    # optional: animation layers (aohm.io.film_layers), any
    ...                                 #   number, then one 'layer-base' block beneath them
    end layer arms
    frames 2
    begin joint.file                    # only for 'figure embedded': the figure itself, and
    ...                                 #   optionally 'seg.file' and 'joint.name' blocks
    end joint.file
    K  0 100 0   0 0 0   0 0 0 ...      # flag, root xyz, θ φ ψ per joint, then x y z of each
                                        # joint named by 'shifts'

Flags: K a whole key; I an inbetween evaluated from the keys (written so that other tools and
people read every frame; a reader checks it agrees with the keys when the ``inbetweener`` line
names this program's inbetweener, and keeps it as saved — baked — when another one made it);
B a baked inbetween, kept as stored. Version 3 made the keys the animation: versions 1 and 2 wrote only K and I, and their I
frames read as B, so an old film opens exactly as it was saved. Version 2 added the ``shifts``
line and its columns (a capture's position channels below the root); a version-1 film has none
and reads as a film whose joints do not slide. The versions and their upgrade steps are
declared once, in :data:`FILM_HEADER` (``aohm.io.header``), which also writes the first line.

The format follows the io rules its sibling formats follow (``aohm.io.text``): '#' starts a
comment on any line (``content_lines``, ``content``); every number is written by
``fmt_number``'s rule (the frame lines through ``fmt_lines``, the whole table at once: Python's
shortest round-trip decimal, no trailing '.0'), so save → load gives arrays identical bit for
bit; the frame lines are read by one reader (``aohm.io.film_frames``), in bulk and correctly
rounded (``aohm.io.decimals.read_rows``), naming the line of anything it refuses; every count
and value is within the one set of limits (``aohm.policy``, ``aohm.io.bounds``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from aohm.errors import FormatError
from aohm.io import bounds
from aohm.io.atomic import SaveError, write_atomic
from aohm.policy import MAX_COORDINATE, MAX_JOINTS
from aohm.io.figure import build_skeleton
from aohm.io.figure_writer import figure_text, names_text, segment_text
from aohm.io.film_figure import figure_reference, resolve_figure
from aohm.io.film_frames import frame_lines, read_frames
from aohm.io.film_layers import layer_lines, read_layers
from aohm.io.film_pins import pin_lines, read_pins, shown_rows
from aohm.io.header import Header
from aohm.io.text import content_lines, count, fmt_number, read_text
from aohm.model.film import Film
from aohm.model.gaps import (
    DEFAULT_INBETWEENING,
    DEFAULT_MODE,
    DEFAULT_TANGENT,
    INBETWEENER,
    MODES,
    TANGENTS,
    Inbetweening,
)
from aohm.model.skeleton import Skeleton

FILM_MAGIC = "AOHM-FILM"
FILM_VERSION = 3


def _shifts_from_1(fields, path):
    """Version 1 → 2: version-1 films had no sliding joints (no 'shifts' line, no columns)."""
    fields.setdefault("shifts", [])
    return fields


def _baked_from_2(fields, path):
    """Version 2 → 3: the inbetweens of a film saved before keys were live were made once by
    INTER-POL and kept; they read as baked, so the film looks exactly as it was saved."""
    fields["I"] = "baked"
    return fields


#: the header reader: versions 1..FILM_VERSION read, one upgrade step per older version (io/header.py)
FILM_HEADER = Header(FILM_MAGIC, FILM_VERSION, "film format", upgrades=(_shifts_from_1, _baked_from_2))
HEADER_KEYS = ("fps", "figure", "joints", "frames")
#: header lines a file may leave out, by the version that introduced them
OPTIONAL_KEYS = {"shifts": 2, "inbetweening": 3, "inbetweener": 3}
BLOCKS = ("joint.file", "seg.file", "joint.name", "joint-keys", "gaps", "layer-base", "pins")
#: the blocks a version introduced (an older file's 'begin gaps' is not a block of its own)
BLOCK_VERSIONS = {"joint-keys": 3, "gaps": 3, "layer-base": 3, "pins": 3}
_fmt = fmt_number


def film_text(
    film: Film,
    embed: str | None = None,
    seg_text: str | None = None,
    figure_ref: str | None = None,
    name_text: str | None = None,
    comment: str | None = None,
) -> str:
    """Text of a film. ``embed`` is the joint.file text to embed (figure 'embedded', with the
    seg.file and joint.name texts if given); otherwise the header names ``figure_ref``
    (default: the film's own figure reference). ``comment``: lines written as '# ' comments
    after the first line (a recovery file says there what it recovers)."""
    sk = film.skeleton
    figure = "embedded" if embed is not None else (figure_ref or film.figure)
    notes = [f"# {line}" for line in comment.splitlines()] if comment else []
    out = [
        FILM_HEADER.line,
        *notes,
        f"fps {_fmt(film.fps)}",
        f"figure {figure}",
        f"joints {len(sk)} {' '.join(sk.names)}",
    ]
    moving = np.flatnonzero(sk.translating)
    if len(moving):
        out.append(f"shifts {len(moving)} {' '.join(sk.names[m] for m in moving)}")
    if film.inbetweening != DEFAULT_INBETWEENING:
        out.append("inbetweening " + " ".join(_inbetweening_words(film.inbetweening)))
    if (~film.keys & ~film.baked).any():
        out.append(f"inbetweener {INBETWEENER}")  # which inbetweener evaluated the I frames
    own = film.joint_key_numbers()
    if own:
        out += [
            "begin joint-keys",
            *(f"{name} {' '.join(map(str, frames))}" for name, frames in own.items()),
            "end joint-keys",
        ]
    gaps = _gap_lines(film)
    if gaps:
        out += ["begin gaps", *gaps, "end gaps"]
    out += layer_lines(film)  # 'begin layer NAME' blocks and the base beneath them
    out += pin_lines(film)  # 'begin pins': joints held at world points
    out.append(f"frames {len(film)}")
    if embed is not None:
        out += ["begin joint.file", embed.rstrip("\n"), "end joint.file"]
        if seg_text is not None:
            out += ["begin seg.file", seg_text.rstrip("\n"), "end seg.file"]
        if name_text is not None:
            out += ["begin joint.name", name_text.rstrip("\n"), "end joint.name"]
    out.append(
        "# flag  root x y z  then θ φ ψ (degrees) per joint in the order above"
        + ("; then x y z (cm) per sliding joint in the 'shifts' order" if len(moving) else "")
    )
    parts = [film.roots, film.angles.reshape(len(film), 3 * len(sk))]
    if len(moving):
        shifts = film.shifts if film.shifts is not None else np.zeros(film.angles.shape)
        parts.append(shifts[:, moving].reshape(len(film), 3 * len(moving)))
    flat = np.concatenate(parts, axis=1)
    out.append(frame_lines(film, flat))
    return "\n".join(out).rstrip("\n") + "\n"


def _inbetweening_words(s: Inbetweening) -> list[str]:
    return [
        "stage2",
        "on" if s.stage2 else "off",
        "contact",
        _fmt(s.contact),
        "floor",
        "none" if s.floor is None else _fmt(s.floor),
        "clamp",
        "on" if s.clamp else "off",
    ]


def _gap_lines(film: Film) -> list[str]:
    """'FRAME mode M tension T continuity C bias B ease IN OUT [tangent T] [flight on]' for each
    key (a whole key or a joint's own) whose settings are not the default ones (the gap's
    settings sit at the key that starts it). ``tangent`` and ``flight`` are written only when
    not the default, so a film without them writes the lines it always did."""
    at = np.flatnonzero(film.keys | film.joint_keys.any(axis=1))
    default, auto = MODES.index(DEFAULT_MODE), TANGENTS.index(DEFAULT_TANGENT)
    odd = at[
        (film.tcb[at] != 0).any(axis=1)
        | (film.ease[at] != 0).any(axis=1)
        | (film.mode[at] != default)
        | (film.tangent[at] != auto)
        | film.flight[at]
    ]
    return [
        f"{i + 1} mode {MODES[int(film.mode[i])]} tension {_fmt(film.tcb[i, 0])} continuity "
        f"{_fmt(film.tcb[i, 1])} bias {_fmt(film.tcb[i, 2])} ease {_fmt(film.ease[i, 0])} {_fmt(film.ease[i, 1])}"
        + (f" tangent {TANGENTS[int(film.tangent[i])]}" if film.tangent[i] != auto else "")
        + (" flight on" if film.flight[i] else "")
        for i in odd
    ]


def save_film(
    film: Film, path, embed: str | None = None, seg_text: str | None = None, progress=None, comment: str | None = None
) -> None:
    """Save atomically, naming the figure so the new file finds it wherever it is written.

    The built-in figure is named 'default'; a figure file on disk is named by its path relative
    to the new film's folder; any other figure (an imported capture, an embedded figure, one
    whose file is gone, one whose path holds a space or '#', which the header line cannot
    carry) is embedded with its segment boxes and display names, so the film stands on its own.
    ``progress`` is accepted for the registry's sake (a film saves in one go).
    """
    ref: str | None = film.figure
    if embed is None and ref != "default":
        ref = figure_reference(film.figure, path)
        if ref is None:
            embed = ""
    problem = bounds.film_problem(film)  # never write what the reader refuses (io/bounds.py)
    if problem:
        raise SaveError(f"{path}: not saved: {problem}")
    name_text = None
    if embed is not None:
        embed = embed or figure_text(film.skeleton)
        seg_text = seg_text if seg_text is not None else segment_text(film.skeleton)
        name_text = names_text(film.skeleton)
    write_atomic(path, film_text(film, embed, seg_text, figure_ref=ref, name_text=name_text, comment=comment))


def parse_film(text: str, path="film") -> Film:
    path = Path(path)
    lines = text.splitlines()
    n_lines = len(lines)
    header: dict[str, tuple[int, list[str]]] = {}
    blocks: dict[str, tuple[int, str]] = {}
    layer_blocks: list[tuple[str, int, str]] = []  # 'begin layer NAME' (version 3): in order
    rows = content_lines(lines)  # the one comment rule (aohm.io.text)
    version = FILM_HEADER.check(next(rows, None), path)
    i = n_lines  # where the frame lines begin (0-based)
    for ln, words in rows:
        if words[0] in HEADER_KEYS or OPTIONAL_KEYS.get(words[0], 1 << 30) <= version:
            if words[0] in header:
                raise FormatError(path, ln, f"{words[0]!r} given twice in the header")
            header[words[0]] = (ln, words[1:])
        elif words[0] == "begin" and len(words) == 3 and words[1] == "layer" and version >= 3:
            layer_blocks.append((words[2], ln + 1, _block(lines, rows, ln, ["end", "layer", words[2]], path)))
        elif (
            words[0] == "begin"
            and len(words) == 2
            and words[1] in BLOCKS
            and BLOCK_VERSIONS.get(words[1], 1) <= version
        ):
            if words[1] in blocks:
                raise FormatError(path, ln, f"a second 'begin {words[1]}' block")
            blocks[words[1]] = (ln + 1, _block(lines, rows, ln, ["end", words[1]], path))
        else:
            i = ln - 1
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
        skeleton = build_skeleton(
            jt,
            path,
            seg[1] if seg else None,
            path,
            nam[1] if nam else None,
            path,
            first_line=jl,
            seg_first_line=seg[0] if seg else 1,
            name_first_line=nam[0] if nam else 1,
        )
        figure_ref = "embedded"
    else:
        skeleton, figure_ref = resolve_figure(w[0], path, ln)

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
            raise FormatError(
                path, ln, f"joints do not match the figure (missing {sorted(missing)}, unknown {sorted(extra)})"
            )
    order = np.array([names.index(n) for n in skeleton.names])

    fields: dict[str, Any] = {}
    if "shifts" in header:
        fields["shifts"] = _shift_names(header["shifts"], skeleton, path)
    if "inbetweener" in header:
        ln, w = header["inbetweener"]
        if len(w) != 1 or not (w[0].isascii() and w[0].isdigit()):
            raise FormatError(path, ln, "inbetweener: expected the version of the inbetweener, a whole number")
        if int(w[0]) > INBETWEENER:
            raise FormatError(
                path,
                ln,
                f"inbetweener: version {w[0]} is newer than this program's ({INBETWEENER}); "
                "open the film with the program that saved it, or bake it there",
            )
        fields["inbetweener"] = int(w[0])
    if "inbetweening" in header:
        fields["inbetweening"] = _read_inbetweening(header["inbetweening"], path)
    fields = FILM_HEADER.upgrade(fields, version, path)
    shift_names = fields.get("shifts", [])
    # I frames another inbetweener evaluated (or an older format's) are kept as they were saved
    i_flag = fields.get("I", "inbetween" if fields.get("inbetweener") == INBETWEENER else "baked")
    extras = {
        "inbetweening": fields.get("inbetweening", DEFAULT_INBETWEENING),
        "blocks": blocks,
        "i_flag": i_flag,
        "layer_blocks": layer_blocks,
    }

    ln, w = header["frames"]
    if len(w) != 1 or not (w[0].isascii() and w[0].isdigit()):
        raise FormatError(path, ln, "frames: expected the number of frames")
    n_frames = count(w[0], path, ln, "frames")
    remaining = n_lines - i
    if n_frames > remaining:  # checked before any allocation: a header cannot claim 10^12 frames
        raise FormatError(path, ln, f"frames: the header claims {n_frames} frames but only {remaining} lines follow")

    width = 1 + 3 + 3 * len(names) + 3 * len(shift_names)
    allowed = ("K", "I", "B") if version >= 3 else ("K", "I")
    flags, data, line_no = read_frames(lines, i, n_frames, width, allowed, path)
    bounds.check_frame_table(
        data, bounds.film_columns(len(names), len(shift_names)), path, lambda k: int(line_no[k])
    )  # one limit for every reader (io/bounds.py)
    return _film(
        skeleton, data, flags, n_frames, names, order, fps, figure_ref, shift_names, path=path, lines=line_no, **extras
    )


def _block(lines, rows, begin: int, end: list[str], path) -> str:
    """The raw text of a 'begin …' block whose 'begin' is on line ``begin``, taking ``rows``
    (the content lines) on to its ``end`` line."""
    for ln, words in rows:
        if words == end:
            return "\n".join(lines[begin : ln - 1])
    raise FormatError(path, begin, f"'{' '.join(['begin', *end[1:]])}' without '{' '.join(end)}'")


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


def _read_inbetweening(entry, path) -> Inbetweening:
    """'inbetweening stage2 on contact 1 floor 0 clamp on' (any order, any of them)."""
    ln, w = entry
    if len(w) % 2:
        raise FormatError(
            path,
            ln,
            "inbetweening: expected pairs of a setting and its value "
            "(stage2 on|off, contact CM, floor CM|none, clamp on|off)",
        )
    got = {}
    for name, value in zip(w[::2], w[1::2]):
        if name in got:
            raise FormatError(path, ln, f"inbetweening: {name!r} given twice")
        if name in ("stage2", "clamp"):
            if value not in ("on", "off"):
                raise FormatError(path, ln, f"inbetweening: {name} must be on or off, not {value!r}")
            got[name] = value == "on"
        elif name in ("contact", "floor"):
            if name == "floor" and value == "none":
                got[name] = None
                continue
            try:
                x = float(value)
            except ValueError:
                x = float("nan")
            if not (np.isfinite(x) and abs(x) <= MAX_COORDINATE) or (name == "contact" and x < 0):
                raise FormatError(
                    path,
                    ln,
                    f"inbetweening: {name} must be a finite number of cm"
                    f"{' (0 or more)' if name == 'contact' else ''}, not {value!r}",
                )
            got[name] = x
        else:
            raise FormatError(
                path, ln, f"inbetweening: unknown setting {name!r} (known: stage2, contact, floor, clamp)"
            )
    return Inbetweening(**got)


_GAP_WORDS = {"mode": 1, "tension": 1, "continuity": 1, "bias": 1, "ease": 2, "tangent": 1, "flight": 1}


def _read_gaps(film: Film, block, path) -> None:
    """The 'gaps' block: per key, 'FRAME mode M tension T continuity C bias B ease IN OUT
    [tangent T] [flight on|off]' (a line without ``tangent``, as every film before tangent types,
    keeps the default one)."""
    first, text = block
    keyed = film.keys | film.joint_keys.any(axis=1)  # the joint-keys block is read first
    for ln, w in content_lines(text, first):
        i = _key_frame(film, w[0], path, ln, "gaps")
        if not keyed[i]:
            raise FormatError(path, ln, f"gaps: frame {w[0]} is not a key-frame (settings belong to keys)")
        at = 1
        while at < len(w):
            name = w[at]
            if name not in _GAP_WORDS:
                raise FormatError(path, ln, f"gaps: unknown setting {name!r} (known: {', '.join(_GAP_WORDS)})")
            vals = w[at + 1 : at + 1 + _GAP_WORDS[name]]
            if len(vals) != _GAP_WORDS[name]:
                raise FormatError(path, ln, f"gaps: {name} needs {_GAP_WORDS[name]} value(s)")
            if name == "mode":
                if vals[0] not in MODES:
                    raise FormatError(path, ln, f"gaps: unknown mode {vals[0]!r} (known: {', '.join(MODES)})")
                film.mode[i] = MODES.index(vals[0])
            elif name == "tangent":
                if vals[0] not in TANGENTS:
                    raise FormatError(path, ln, f"gaps: unknown tangent {vals[0]!r} (known: {', '.join(TANGENTS)})")
                film.tangent[i] = TANGENTS.index(vals[0])
            elif name == "flight":
                if vals[0] not in ("on", "off"):
                    raise FormatError(path, ln, f"gaps: flight is on or off, not {vals[0]!r}")
                if vals[0] == "on" and i == np.flatnonzero(film.keys)[-1]:
                    raise FormatError(path, ln, f"gaps: flight on at frame {w[0]}, the last key: no gap starts there")
                film.flight[i] = vals[0] == "on"
            else:
                try:
                    x = np.array([float(v) for v in vals])
                except ValueError:
                    x = np.array([np.nan])
                lo = 0.0 if name == "ease" else -1.0
                if not (np.isfinite(x).all() and (x >= lo).all() and (x <= 1).all()):
                    raise FormatError(
                        path,
                        ln,
                        f"gaps: {name} must be {'fractions in [0, 1]' if name == 'ease' else 'in [-1, 1]'}, "
                        f"not {' '.join(vals)}",
                    )
                if name == "ease":
                    film.ease[i] = x
                else:
                    film.tcb[i, ("tension", "continuity", "bias").index(name)] = x[0]
            at += 1 + _GAP_WORDS[name]


def _key_frame(film: Film, word: str, path, ln: int, what: str) -> int:
    if not (word.isascii() and word.isdigit()) or not 1 <= int(word) <= len(film):
        raise FormatError(path, ln, f"{what}: frame {word!r} is not a frame of the film (1 to {len(film)})")
    return int(word) - 1


def _read_joint_keys(film: Film, block, path) -> None:
    """The 'joint-keys' block: 'JOINT FRAME ...' per joint keyed on its own timing."""
    first, text = block
    sk = film.skeleton
    for ln, w in content_lines(text, first):
        if w[0] not in sk.index:
            raise FormatError(path, ln, f"joint-keys: {w[0]!r} is not a joint of the figure")
        j = sk.index[w[0]]
        for word in w[1:]:
            i = _key_frame(film, word, path, ln, "joint-keys")
            if film.keys[i]:
                raise FormatError(
                    path, ln, f"joint-keys: frame {word} is a whole key already (every joint is keyed there)"
                )
            film.joint_keys[i, j] = True
            film.baked[i] = False


def _film(
    skeleton,
    data,
    flags,
    n_frames,
    names,
    order,
    fps,
    figure_ref,
    shift_names=(),
    *,
    path="film",
    lines=None,
    inbetweening=DEFAULT_INBETWEENING,
    blocks=None,
    i_flag="inbetween",
    layer_blocks=(),
) -> Film:
    flags = np.asarray(flags)
    keys = flags == "K"
    baked = (flags == "B") | (~keys if i_flag == "baked" else False)
    roots = data[:, :3]
    j = len(names)
    angles = data[:, 3 : 3 + 3 * j].reshape(n_frames, j, 3)[:, order]
    shifts = None
    if len(shift_names):
        shifts = np.zeros((n_frames, len(skeleton), 3))
        cols = np.array([skeleton.index[n] for n in shift_names])
        shifts[:, cols] = data[:, 3 + 3 * j :].reshape(n_frames, len(shift_names), 3)
    film = Film(
        skeleton, roots, angles, keys, fps=fps, figure=figure_ref, shifts=shifts, baked=baked, inbetweening=inbetweening
    )
    blocks = blocks or {}
    if "joint-keys" in blocks:
        _read_joint_keys(film, blocks["joint-keys"], path)
    if "gaps" in blocks:
        _read_gaps(film, blocks["gaps"], path)
    if "pins" in blocks:
        read_pins(film, blocks["pins"], path)
    if layer_blocks or "layer-base" in blocks:
        if film.pins:  # the layers are put over the base again; the pinned frames are as shown
            rows = shown_rows(film)
            held = film.roots[rows].copy(), film.angles[rows].copy()
        read_layers(film, list(layer_blocks), blocks.get("layer-base"), order, path)
        if film.pins:
            film.roots[rows], film.angles[rows] = held
    #: where each frame is in the file, so a check of the frames against their keys names the line
    film.source = (path, lines)
    return film


def load_film(path, progress=None) -> Film:
    """A .film file. ``progress`` is accepted for the registry's sake (a film reads in one go)."""
    return parse_film(read_text(path, header=FILM_HEADER), path)  # the header looked at first
