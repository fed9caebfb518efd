"""AOHM — Animation Of Human Motion (after Mahmud, Bilkent University, 1991)."""

from pathlib import Path

__version__ = "0.1.0"

#: Folder of the default figure and the system menu commands (joint.file, seg.file, ...).
DATA_DIR = Path(__file__).resolve().parent.parent / "data"
#: Example films shipped with the program.
FILMS_DIR = Path(__file__).resolve().parent.parent / "films"
