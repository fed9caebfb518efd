"""File formats as adapters, chosen by suffix through one registry (DESIGN.md section 2).

Each entry names a reader (path, progress → Film) and optionally a writer (film, path, progress →
list of what the format dropped, for the message). ``progress`` is a callable(fraction 0..1) or
None; formats that read or write in one go accept and ignore it. Readers are imported lazily so a format's module is only
loaded when a file of its kind is opened. The native film format is the lossless one.
"""

from __future__ import annotations

import importlib
from pathlib import Path

from aohm.errors import FormatError
from aohm.model.film import Film

#: suffix -> (kind, "module:reader", "module:writer" or None)
FORMATS: dict[str, tuple[str, str, str | None]] = {
    ".film": ("film", "aohm.io.film:load_film", "aohm.io.film:save_film"),
    ".file": ("skeleton", "aohm.io.registry:load_skeleton_as_film", None),
    ".bvh": ("bvh", "aohm.io.bvh:load_bvh", "aohm.io.bvh:save_bvh"),
}


def _resolve(spec: str):
    mod, fn = spec.split(":")
    return getattr(importlib.import_module(mod), fn)


def kind_of(path) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise FormatError(path, None, f"unknown file kind {suffix or '(no suffix)'!r}; "
                                      f"expected one of {', '.join(sorted(FORMATS))}")
    return FORMATS[suffix][0]


def load_skeleton_as_film(path, progress=None) -> Film:
    """A figure file is a one-frame film in the initial orientation (DESIGN.md section 4)."""
    from aohm import DATA_DIR
    from aohm.io.figure import default_skeleton, load_skeleton

    p = Path(path).resolve()
    if p == (DATA_DIR / "joint.file").resolve():  # the built-in figure keeps its name
        return Film.single(default_skeleton(), figure="default")
    return Film.single(load_skeleton(p), figure=str(p))


def load_any(path, progress=None) -> Film:
    kind_of(path)
    return _resolve(FORMATS[Path(path).suffix.lower()][1])(path, progress=progress)


def save_any(film: Film, path, progress=None):
    kind_of(path)
    writer = FORMATS[Path(path).suffix.lower()][2]
    if writer is None:
        raise FormatError(path, None, "this file kind can be read but not written")
    return _resolve(writer)(film, path, progress=progress)
