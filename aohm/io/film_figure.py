"""How a film names its figure in its header line ('figure default', a joint.file path, or
'embedded'), both ways: the reference a saved film writes, and the figure a read film names."""

from __future__ import annotations

import os
import re
from pathlib import Path

from aohm.errors import FormatError
from aohm.io.figure import default_skeleton, load_skeleton
from aohm.model.skeleton import Skeleton

#: What the header line cannot carry in a path: a space (it ends the word) or '#' (a comment).
_UNNAMEABLE = re.compile(r"[\s#]")


def nameable(ref: str) -> bool:
    """A figure file the header line can name: an absolute path to a file, without a space or
    a '#'."""
    return (
        ref not in ("default", "embedded", "")
        and not _UNNAMEABLE.search(ref)
        and Path(ref).is_absolute()
        and Path(ref).is_file()
    )


def figure_reference(ref: str, film_path) -> str | None:
    """The header's reference to the figure file ``ref`` (absolute) for a film saved at
    ``film_path``: its path relative to the film's folder (absolute on another drive), so the
    new file finds it wherever it is written; None when the figure must be embedded instead
    ('embedded', a file that is gone, a path the header line cannot carry)."""
    fig = Path(ref)
    if ref == "embedded" or not (fig.is_absolute() and fig.is_file()):
        return None
    try:
        ref = os.path.relpath(fig, Path(film_path).resolve().parent)
    except ValueError:  # another drive: keep it absolute
        ref = str(fig)
    return None if _UNNAMEABLE.search(ref) else ref


def resolve_figure(ref: str, film_path: Path, line: int) -> tuple[Skeleton, str]:
    """The figure a film names, and the reference to keep: 'default' or an absolute path."""
    if ref == "default":
        return default_skeleton(), "default"
    p = Path(ref)
    if not p.is_absolute():
        p = Path(film_path).parent / p
    try:
        found = p.exists()
    except OSError as e:  # a name too long for the file system, ...
        raise FormatError(
            film_path, line, f"figure file {ref[:80]}{'…' if len(ref) > 80 else ''}: {e.strerror or e}"
        ) from None
    if not found:
        raise FormatError(film_path, line, f"figure file {ref} not found (looked for {p})")
    return load_skeleton(p), str(p.resolve())
