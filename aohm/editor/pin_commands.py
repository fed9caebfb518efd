"""Undoable edits of a film's pins: pin a joint over a range (at a point, or where it is), take
a pin off, and the window's shortcut that pins or unpins the selected hand or foot.

A pin edit is a film edit (``FilmEdit``): the pins change, the frames they reach are evaluated
again and the keys inside a new pin hold it (``aohm.interp.pins.set_pins``); undo gives back the
film as it was, to the bit.
"""

from __future__ import annotations

import numpy as np

from aohm.editor.commands import FilmEdit
from aohm.editor.session import Session, Snapshot
from aohm.interp import live
from aohm.interp.pins import automatic_contacts, misses, set_pins
from aohm.kinematics.fk import forward
from aohm.model.pins import Pin, PinError, check_joint, make, make_release, overlapping


def joint_place(film, joint: str, frame: int) -> np.ndarray:
    """Where ``joint`` is at 1-based ``frame``, as the frames show it (world cm)."""
    i = frame - 1
    sh = None if film.shifts is None else film.shifts[[i]]
    return forward(film.skeleton, film.roots[[i]], film.angles[[i]], sh).positions[0, film.skeleton.index[joint]]


class PinEdit(FilmEdit):
    """The film's pins become ``pins``."""

    def __init__(self, session: Session, pins, label: str):
        self.pins = tuple(pins)
        super().__init__(session, label)
        #: the frames where a pin cannot be held, for the window's message
        self.notes = [m.words() for m in misses(self.after_film)]
        del self.after_film

    def _make(self, snap: Snapshot) -> Snapshot:
        film = snap.film
        assert film is not None  # a film edit's own copy of the film
        set_pins(film, self.pins)
        live.settle(film)  # (a film edit whose pins changed is kept whole: settled here)
        if snap.current:
            snap.pose = film.load_frame(min(snap.current, len(film)))
        self.after_film = film
        return snap


class AddPin(PinEdit):
    def __init__(self, session: Session, joint: str, first: int, last: int, at=None, blend: int = 0):
        film = session.film
        session.settle()
        check_joint(film.skeleton, joint)
        if at is None:
            make(film.skeleton, len(film), joint, first, last, (0, 0, 0), blend)  # the range is checked first
            at = joint_place(film, joint, first)
        pin = make(film.skeleton, len(film), joint, first, last, at, blend)
        other = overlapping(film.pins, joint, first, last)
        if other is not None:
            raise PinError(f"{joint} is pinned already over frames {other.first}-{other.last}")
        self.pin = pin
        super().__init__(session, (*(film.pins or ()), pin), f"pin {pin.label()}")


class ReleaseContact(PinEdit):
    """Stage 2 stops holding ``joint``'s limb as a contact over the gaps inside frames
    ``first``..``last`` (its automatic contact, released by the animator)."""

    def __init__(self, session: Session, joint: str, first: int, last: int):
        film = session.film
        session.settle()
        pin = make_release(film.skeleton, len(film), joint, first, last)
        other = overlapping(film.pins, joint, first, last)
        if other is not None:
            raise PinError(f"{joint} has a pin over frames {other.first}-{other.last} already: release that first")
        self.pin = pin
        super().__init__(session, (*(film.pins or ()), pin), f"release the contact of {joint} in frames {first}-{last}")


class RemovePin(PinEdit):
    def __init__(self, session: Session, pin: Pin):
        pins = tuple(p for p in session.film.pins or () if p is not pin)
        if len(pins) == len(session.film.pins or ()):
            raise PinError(f"the film has no pin {pin.label()}")
        word = "hold the contact of" if pin.release else "release pin"
        super().__init__(
            session,
            pins,
            f"{word} {pin.joint} frames {pin.first}-{pin.last} again"
            if pin.release
            else f"{word} {pin.joint} frames {pin.first}-{pin.last}",
        )


def gap_range(film, frame: int) -> tuple[int, int]:
    """1-based frames from the key at or before ``frame`` to the next key (a key's pin holds over
    the gap that follows it, as stage 2 holds a contact between two keys)."""
    kf = np.flatnonzero(film.keys) + 1
    before = kf[kf <= frame]
    after = kf[kf > frame]
    first = int(before[-1]) if len(before) else 1
    last = int(after[0]) if len(after) else len(film)
    return first, max(last, first)


def toggle_pin(session: Session, joint: str):
    """The command the shortcut runs: release the pin of ``joint`` over the frame on show, or
    pin it where it is from the key at or before that frame to the next key."""
    frame = session.current or 1
    for pin in session.film.pins or ():
        if pin.joint == joint and pin.first <= frame <= pin.last:
            return RemovePin(session, pin)
    first, last = gap_range(session.film, frame)
    return AddPin(session, joint, first, last)


def toggle_release(session: Session, joint: str):
    """The command the release shortcut runs: where stage 2 holds ``joint``'s limb as a contact
    in the gap on show, release it there; where it is released, hold it again."""
    frame = session.current or 1
    for pin in session.film.pins or ():
        if pin.joint == joint and pin.release and pin.first <= frame <= pin.last:
            return RemovePin(session, pin)
    j = session.film.skeleton.index[joint]
    for a, b, _name, end in automatic_contacts(session.film):
        if end == j and a <= frame <= b:
            return ReleaseContact(session, joint, a, b)
    raise PinError(
        f"the inbetweener holds no contact of {joint} at frame {frame} "
        "(a hand or a foot within the contact tolerance at both keys of the gap)"
    )
