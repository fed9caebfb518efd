"""Opening and saving films from the editor (SAVE-FILM / LOAD-FILM, File → Import/Export BVH).

Formats are chosen by suffix through :mod:`aohm.io.registry`; every write is atomic, so a
failed save leaves the old file whole. A film whose figure is not a file on disk (an imported
capture) embeds its figure when saved as ``.film`` so the file stands on its own.
"""

from __future__ import annotations

from pathlib import Path

from aohm.interp import live
from aohm.io.bvh_export import export_message as bvh_export_message
from aohm.io.registry import read, save_any
from aohm.model.film import Film
from aohm.policy import existing


def open_film(path, progress=None) -> tuple[Film, list[str]]:
    """LOAD-FILM: a .film, a joint.file (one frame in the initial orientation) or a .bvh, and
    what the reading could not carry over exactly (a BVH import's notes; none for the others)."""
    got = read(existing(Path(path)), progress=progress)
    live.check_agrees(got.value)  # a .film's inbetweens agree with its keys, or it is refused
    return got.value, list(got.notes)


def export_message(path, film: Film, dropped: list[str]) -> str:
    """What an export wrote and dropped (the BVH writer's own wording when it has one)."""
    if Path(path).suffix.lower() == ".bvh":
        return bvh_export_message(path, film, dropped)
    msg = f"saved {Path(path).name} ({len(film)} frame{'' if len(film) == 1 else 's'})"
    return msg + (" — not kept in this format: " + "; ".join(dropped) if dropped else "")


def save_film_as(film: Film, path, progress=None) -> list[str]:
    """Write ``film`` to ``path`` by suffix (a .film names or embeds its figure itself); returns
    what the format dropped."""
    return save_any(film, Path(path), progress=progress)
