"""Shared output helpers for subcommands: JSON printing, number formatting and saving films."""

from __future__ import annotations

import json
import math
import sys

import numpy as np

from aohm.io.registry import load_any, save_any
from aohm.model.film import frame_ranges
from aohm.policy import existing


def _default(o):
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(type(o))


def _finite(obj):
    """NaN and infinities become null: JSON has no NaN (json.dump would write invalid JSON)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, (np.ndarray, np.generic)):
        return _finite(obj.tolist())
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def print_json(obj) -> None:
    json.dump(_finite(obj), sys.stdout, default=_default, indent=2, ensure_ascii=False, allow_nan=False)
    sys.stdout.write("\n")


def floats(v) -> list[float]:
    """Numbers for --json: every digit kept (people's lines round with :func:`number`)."""
    return [float(x) for x in np.asarray(v).ravel()]


def rounded(v, digits: int = 6):
    return [round(float(x), digits) for x in np.asarray(v).ravel()]


def plural(n: int, word: str, many: str | None = None) -> str:
    """'1 frame', '2 frames', '0 frames' (``many`` for irregular words: 'key-frame' is regular)."""
    return f"{n} {word if n == 1 else (many or word + 's')}"


#: Below this a length in cm (or an angle in degrees) is rounding noise, not something to show.
NOISE = 1e-6


def number(value, digits: int = 3) -> str:
    """A measured number for people: ``digits`` significant digits, never an exponent, and 0 for
    anything under :data:`NOISE` (a foot slide of 1.6e-14 cm is 0 cm). ``--json`` keeps the full
    value; this is only for the lines people read."""
    v = float(value)
    if not math.isfinite(v):
        return "n/a" if math.isnan(v) else ("∞" if v > 0 else "-∞")
    if abs(v) < NOISE:
        return "0"
    return np.format_float_positional(float(f"{v:.{digits}g}"), trim="-")


def ranges(numbers, empty: str = "none") -> str:
    """[1, 2, 3, 7] → '1-3, 7'; ``empty`` for no numbers (``aohm.model.film.frame_ranges``)."""
    return frame_ranges(numbers, empty)


def xyz(v, spec: str = ".4f") -> str:
    """'(x, y, z)' with each number formatted by ``spec``."""
    return "(" + ", ".join(format(float(x), spec) for x in np.asarray(v).ravel()) + ")"


#: The words every command's help uses for what it reads when given no film.
DEFAULT_FIGURE = "default: the default figure that ships with the program, as a one-frame film"


def film_or_default(path):
    """The film at ``path`` or, given none, the default figure packaged with the program as a
    one-frame film in the initial orientation (as ``aohm info`` reads it), so that every example
    runs from any folder, a wheel's included."""
    if path is None:
        from aohm import DATA_DIR

        return load_any(DATA_DIR / "joint.file")
    return load_film(path)


def film_label(path) -> str:
    """How a report names the film it read: its path, or the default figure."""
    return "the default figure" if path is None else str(path)


def save_output(film, path) -> list:
    """Write a subcommand's film by suffix (aohm.io.registry: a .film names or embeds its
    figure itself); returns what the format dropped. The inbetweens the subcommand's key edits
    reach are evaluated first, so every film written agrees with its keys."""
    from aohm.interp import live  # noqa: PLC0415 (the inbetweener loads only for a film to write)

    live.settle(film)
    return list(save_any(film, path) or [])


def load_film(path):
    """The film in ``path`` (a .film, a figure file, a .bvh), after the one message for a
    missing file; a .film whose evaluated inbetweens (I lines) contradict its keys is refused
    on that frame's line (FormatError: exit 2)."""
    film = load_any(existing(path))
    if getattr(film, "source", None) is not None and (~film.keys & ~film.baked).any():
        # only a film read with evaluated inbetweens has any to check; the inbetweener is
        # imported for it alone, so a figure or a key-only film reads fast
        from aohm.interp import live  # noqa: PLC0415

        live.check_agrees(film)
    return film
