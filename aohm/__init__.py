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
#: Example films shipped with the program (``aohm gui --demo NAME`` opens NAME.film from here).
FILMS_DIR = _shipped("films")


def demo_film(name: str) -> Path:
    """The shipped example film called ``name`` ('wave' or 'wave.film'); the error names the
    demos there are."""
    stem = name[:-5] if name.endswith(".film") else name
    path = FILMS_DIR / f"{stem}.film"
    if not path.is_file():
        names = ", ".join(demo_names()) or "none"
        raise AohmError(f"no demo film called {name!r} (the demos: {names})")
    return path


def demo_names() -> list[str]:
    return sorted(p.stem for p in FILMS_DIR.glob("*.film"))
