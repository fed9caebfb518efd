"""Opening and saving films from the editor (SAVE-FILM / LOAD-FILM, File → Import/Export BVH).

Formats are chosen by suffix through :mod:`aohm.io.registry`; every write is atomic, so a
failed save leaves the old file whole. A film whose figure is not a file on disk (an imported
capture) embeds its figure when saved as ``.film`` so the file stands on its own.
"""

from __future__ import annotations

import importlib
from pathlib import Path

from aohm.errors import AohmError
from aohm.model.film import Film


class NotAvailable(AohmError):
    """A function whose part of the program is not installed or not built yet."""


def optional(module: str, name: str, what: str):
    """``module.name`` if that part of the program exists, else NotAvailable naming ``what``."""
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as e:
        if e.name and module.startswith(e.name):
            raise NotAvailable(f"{what} is not available yet") from None
        raise
    fn = getattr(mod, name, None)
    if fn is None:
        raise NotAvailable(f"{what} is not available yet")
    return fn


def available(module: str, name: str) -> bool:
    try:
        optional(module, name, "")
        return True
    except NotAvailable:
        return False
    except Exception:  # a module being written right now may not import yet
        return False


def open_film(path, progress=None) -> Film:
    """LOAD-FILM: a .film, a joint.file (one frame in the initial orientation) or a .bvh."""
    from aohm.io.registry import kind_of, load_any

    p = Path(path)
    if not p.exists():
        raise AohmError(f"{p}: no such file")
    if kind_of(p) == "bvh":
        return import_bvh(p, progress)[0]
    return load_any(p)


def import_bvh(path, progress=None) -> tuple[Film, list[str]]:
    """A BVH capture as a film, and the import's notes (what it could not carry over exactly)."""
    read_bvh = optional("aohm.io.bvh", "read_bvh", "BVH import")
    result = read_bvh(path, progress)
    return result.film, list(getattr(result, "notes", []) or [])


def export_message(path, film: Film, dropped: list[str]) -> str:
    """What an export wrote and dropped (the BVH writer's own wording when it has one)."""
    if Path(path).suffix.lower() == ".bvh":
        try:
            return optional("aohm.io.bvh", "export_message", "")(path, film, dropped)
        except NotAvailable:
            pass
    msg = f"saved {Path(path).name} ({len(film)} frames)"
    return msg + (" — not kept in this format: " + "; ".join(dropped) if dropped else "")


def _figure_text(film: Film) -> str | None:
    """joint.file text to embed, or None when the film can refer to its figure file by name."""
    fig = film.figure
    if fig == "default" or (fig.endswith(".file") and Path(fig).is_file()):
        return None
    try:  # written from the skeleton itself: exact for imported captures and embedded figures
        return optional("aohm.io.figure_writer", "figure_text", "")(film.skeleton)
    except NotAvailable:
        pass
    src = film.skeleton.source
    if src and src.endswith(".file") and Path(src).is_file():
        return Path(src).read_text(encoding="utf-8")
    raise AohmError("this film's figure has no joint.file to embed; export it as BVH instead")


def save_film_as(film: Film, path, progress=None) -> list[str]:
    """Write ``film`` to ``path`` by suffix; returns what the format dropped."""
    from aohm.io.film import save_film
    from aohm.io.registry import kind_of, save_any

    p = Path(path)
    kind = kind_of(p)
    if kind == "film":
        embed = _figure_text(film)
        if embed is None and film.figure != "default" and not Path(film.figure).is_absolute():
            # a figure path relative to the old file: write it absolute so the new file finds it
            film = film.copy()
            film.figure = str(Path(film.figure).resolve())
        save_film(film, p, embed=embed)
        return []
    if kind == "bvh":
        save_bvh = optional("aohm.io.bvh", "save_bvh", "BVH export")
        dropped = save_bvh(film, p, progress=progress) if progress is not None else save_bvh(film, p)
        return list(dropped or [])
    return list(save_any(film, p) or [])
