"""Every file format, read and written through one registry (docs/design.md section 2).

Each :class:`FileFormat` names its kind, what a file of it holds, the suffixes that choose it
(films and pictures are chosen by the name of the file; menu-command and path files are named
by the caller, who knows which it asked for), a reader and a writer (or None):

- reader ``(path, progress=None, **context) -> value`` or a :class:`Read` (value and notes);
- writer ``(value, path, progress=None, **options) -> list of what the format dropped``.

:func:`read` and :func:`write` are the one interface: :func:`read` always gives a
:class:`Read`, whose ``notes`` say what the reading could not carry over exactly (a BVH
import's) or skipped (the FormatError of each broken menu command); :func:`write` gives the
list of what the format could not keep, for the message. ``progress`` is a callable(fraction
0..1) or None; formats that read or write in one go accept and ignore it. Readers and writers
are imported lazily so a format's module is only loaded when a file of its kind is used. The
native film format is the lossless one. :func:`load_any` / :func:`save_any` are the film
shorthands (the kind from the suffix).

To add a format: a module under aohm/io with its reader and writer (its header declared with
:class:`aohm.io.header.Header` if it is versioned text), and one line in ``FILE_FORMATS``.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from aohm import DATA_DIR
from aohm.errors import FormatError
from aohm.model.film import Film


@dataclass(frozen=True)
class FileFormat:
    kind: str  # the word messages and --json reports use
    holds: str  # what reading gives: 'film', 'menu commands', 'paths', 'pictures'
    suffixes: tuple[str, ...]  # the suffixes that choose it; () = only when the caller names it
    reader: str | None  # "module:function"
    writer: str | None


@dataclass
class Read:
    """What a reader gave: the value (a Film, commands, paths, pictures) and its notes."""

    value: Any
    notes: list = field(default_factory=list)


FILE_FORMATS: tuple[FileFormat, ...] = (
    FileFormat("film", "film", (".film",), "aohm.io.film:load_film", "aohm.io.film:save_film"),
    FileFormat(
        "skeleton", "film", (".file",), "aohm.io.registry:load_skeleton_as_film", "aohm.io.figure_writer:save_figure"
    ),
    FileFormat("bvh", "film", (".bvh",), "aohm.io.registry:read_bvh_with_notes", "aohm.io.bvh_export:save_bvh"),
    FileFormat(
        "menu-commands", "menu commands", (), "aohm.io.registry:read_mcom_with_errors", "aohm.io.mcom:save_mcom"
    ),
    FileFormat("paths", "paths", (".path",), "aohm.io.path_file:load_paths", "aohm.io.path_file:save_paths"),
    # pictures of a film (the thesis's raster films); a folder of numbered PNGs is one too
    # (raster.py). Its writer takes pictures, not a film (rendering them is aohm.render's), with
    # fps=, and its progress counts the pictures written: their number is not known beforehand.
    FileFormat(
        "raster", "pictures", (".png", ".gif", ".mp4"), "aohm.io.raster:load_raster", "aohm.io.raster:write_raster"
    ),
)
BY_KIND: dict[str, FileFormat] = {f.kind: f for f in FILE_FORMATS}

#: suffix -> (kind, "module:reader", "module:writer" or None) of the formats that hold a film
FORMATS: dict[str, tuple[str, str | None, str | None]] = {
    s: (f.kind, f.reader, f.writer) for f in FILE_FORMATS if f.holds == "film" for s in f.suffixes
}
#: the suffixes of pictures (aohm.io.raster)
RASTER_SUFFIXES: tuple[str, ...] = BY_KIND["raster"].suffixes


def _resolve(spec: str):
    mod, fn = spec.split(":")
    return getattr(importlib.import_module(mod), fn)


def kind_of(path) -> str:
    """The kind of film file ``path`` names by its suffix ('film', 'skeleton', 'bvh')."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise FormatError(
            path, None, f"unknown file kind {suffix or '(no suffix)'!r}; expected one of {', '.join(sorted(FORMATS))}"
        )
    return FORMATS[suffix][0]


def format_of(path, kind: str | None = None) -> FileFormat:
    """The format ``kind`` names, or (None) the film format the suffix of ``path`` names."""
    if kind is None:
        return BY_KIND[kind_of(path)]
    if kind not in BY_KIND:
        raise ValueError(f"no file format {kind!r} (known: {', '.join(BY_KIND)})")
    return BY_KIND[kind]


def read(path, kind: str | None = None, progress=None, **context) -> Read:
    """Read ``path`` as ``kind`` (None: a film, by suffix); ``context`` goes to the reader (the
    joints a menu-command file may name, the figure a path file is checked against)."""
    fmt = format_of(path, kind)
    if fmt.reader is None:
        raise FormatError(path, None, "this file kind can be written but not read")
    got = _resolve(fmt.reader)(path, progress=progress, **context)
    return got if isinstance(got, Read) else Read(got, [])


def write(value, path, kind: str | None = None, progress=None, **options) -> list[str]:
    """Write ``value`` to ``path`` as ``kind`` (None: a film, by suffix); what the format dropped.
    ``options`` go to the writer (``comment``: lines written as comments after the header)."""
    fmt = format_of(path, kind)
    if fmt.writer is None:
        raise FormatError(path, None, "this file kind can be read but not written")
    return list(_resolve(fmt.writer)(value, path, progress=progress, **options) or [])


# --- adapters of readers that say more than the value -------------------------------------------


def load_skeleton_as_film(path, progress=None) -> Film:
    """A figure file is a one-frame film in the initial orientation (docs/design.md section 4)."""
    # lazy, as every reader here (module docstring): the format's module loads when it is used
    from aohm.io.figure import default_skeleton, load_skeleton

    p = Path(path).resolve()
    if p == (DATA_DIR / "joint.file").resolve():  # the built-in figure keeps its name
        return Film.single(default_skeleton(), figure="default")
    return Film.single(load_skeleton(p), figure=str(p))


def read_bvh_with_notes(path, progress=None) -> Read:
    """A capture as a film, with what the import could not carry over exactly."""
    from aohm.io.bvh import read_bvh  # lazy, as every reader here (module docstring)

    imp = read_bvh(path, progress)
    return Read(imp.film, list(imp.notes))


def read_mcom_with_errors(path, progress=None, *, joints=None, points=None) -> Read:
    """Menu commands (aohm.io.mcom records); the notes are the FormatErrors of the skipped ones."""
    from aohm.io.mcom import read_mcom  # lazy, as every reader here (module docstring)

    commands, errors = read_mcom(path, joints=joints, points=points)
    return Read(commands, errors)


# --- films -----------------------------------------------------------------------------------


def load_any(path, progress=None) -> Film:
    """The film in ``path`` (a .film, a figure file, a .bvh, by suffix), without the notes."""
    return read(path, progress=progress).value


def save_any(film: Film, path, progress=None, **options) -> list[str]:
    """Write ``film`` to ``path`` in the format its suffix names; what the format dropped."""
    return write(film, path, progress=progress, **options)
