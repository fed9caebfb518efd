"""The pins of a film in its file (docs/formats.md, "Pins").

    begin pins
    LWRIST 11 30 at 12.5 80 30 blend 4        # joint, frames first last, world point (cm), blend
    RANKLE 1 61 at -9.3 8.1 0                 # blend 0 may be left out
    LANKLE 5 9 release                        # stage 2 does not hold the left foot in frames 5-9
    end pins

The frame lines hold the frames as shown, pins held; reading keeps them so (the pins are
held again at the next edit of the frames they reach).
"""

from __future__ import annotations

import numpy as np

from aohm.errors import FormatError
from aohm.io.text import fmt_number
from aohm.model.pins import Pin, PinError, make, make_release, overlapping, span_mask

_fmt = fmt_number


def pin_lines(film) -> list[str]:
    """The 'pins' block of a film with pins (nothing without)."""
    if not film.pins:
        return []
    out = ["begin pins"]
    for pin in film.pins:
        if pin.release:
            out.append(f"{pin.joint} {pin.first} {pin.last} release")
            continue
        line = f"{pin.joint} {pin.first} {pin.last} at " + " ".join(_fmt(float(x)) for x in pin.at)
        if pin.blend:
            line += f" blend {pin.blend}"
        out.append(line)
    out.append("end pins")
    return out


def read_pins(film, block, path) -> None:
    """Put the pins of a 'pins' block (first line, text) on the film, in place."""
    first_line, text = block
    pins: list[Pin] = []
    for k, line in enumerate(text.splitlines()):
        ln = first_line + k
        w = line.split("#", 1)[0].split()
        if not w:
            continue
        release = len(w) == 4 and w[3] == "release"
        if not release and (len(w) not in (7, 9) or w[3] != "at" or (len(w) == 9 and w[7] != "blend")):
            raise FormatError(
                path, ln, "pin: expected 'JOINT FIRST LAST at X Y Z [blend N]' or 'JOINT FIRST LAST release'"
            )
        try:
            first, last = int(w[1]), int(w[2])
            blend = int(w[8]) if len(w) == 9 and not release else 0
        except ValueError:
            raise FormatError(path, ln, "pin: the frames and the blend are whole numbers") from None
        try:
            pin = (
                make_release(film.skeleton, len(film), w[0], first, last)
                if release
                else make(film.skeleton, len(film), w[0], first, last, w[4:7], blend)
            )
        except PinError as e:
            raise FormatError(path, ln, f"pin: {e}") from None
        if overlapping(pins, pin.joint, pin.first, pin.last) is not None:
            raise FormatError(path, ln, f"pin: a second pin on {pin.joint} over frames {pin.first}-{pin.last}")
        pins.append(pin)
    film.pins = tuple(pins) or None


def shown_rows(film) -> np.ndarray:
    """0-based frames a pin may have changed: their frame lines are the frames as shown."""
    return np.flatnonzero(span_mask(film.pins, len(film)))
