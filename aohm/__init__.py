"""AOHM — Animation Of Human Motion (after Mahmud, Bilkent University, 1991)."""

from importlib.resources import files
from pathlib import Path
from aohm.errors import AohmError

__version__ = "0.1.0"


def _shipped(folder: str) -> Path:
    """A folder of files that ship with the program. An installed copy (a wheel, ``pip install .``)
    has it inside the package as package data (pyproject.toml maps the top-level folder into
    aohm/); a source checkout or an editable install reads the top-level folder itself, which is
    the one to edit."""
    packaged = files(__name__) / folder
    if packaged.is_dir():
        return Path(str(packaged))  # wheels install unzipped: a real folder the readers can open
    return Path(__file__).resolve().parent.parent / folder


#: Folder of the default figure and the system menu commands (joint.file, seg.file, ...).
DATA_DIR = _shipped("data")
#: Example films shipped with the program (``aohm gui --demo NAME`` opens NAME.film from here), and
#: one motion capture, ``capture.bvh``, with its licence beside it.
FILMS_DIR = _shipped("films")

#: What a demo may be: a film, or a capture that opens as a film.
DEMO_SUFFIXES = (".film", ".bvh")


def demo_film(name: str) -> Path:
    """The shipped example called ``name`` ('wave', 'wave.film', 'capture' or 'capture.bvh');
    the error names the demos there are."""
    suffix = Path(name).suffix
    stem, suffixes = (name[: -len(suffix)], (suffix,)) if suffix in DEMO_SUFFIXES else (name, DEMO_SUFFIXES)
    for s in suffixes:
        path = FILMS_DIR / f"{stem}{s}"
        if "/" not in stem and path.is_file():
            return path
    names = ", ".join(demo_names()) or "none"
    raise AohmError(f"no demo film called {name!r} (the demos: {names})")


def demo_names() -> list[str]:
    return sorted({p.stem for s in DEMO_SUFFIXES for p in FILMS_DIR.glob(f"*{s}")})
