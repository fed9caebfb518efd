"""Pins: a joint held at a world point over a frame range (a hand on a table, a foot on the floor).

A pin names a joint, a 1-based frame range [first, last], a world point (cm) and a blend of
``blend`` frames either side: over its range the joint is at the point; in the blend its goal
eases from where the frames put it to the point (the cosine ease of ``aohm.model.layers``,
C1 where it begins and ends), so the limb takes the pin up and lets it go without a jump.

Pins act last, after the keys' inbetweens (thesis sections 3.2.2–3.2.3, whose stage 2 holds
contacts the same way, by limb reach) and after the layers: ``aohm.interp.pins`` moves the
pinned limb by reach so the joint lands on its goal, inside the joint limits. A key inside a
pin's range holds the pin too: an edit of the key (a drag of the pelvis) is followed by the
pinned limb at once, so the feet stay on the floor while the body moves. A "where it is" pin
is a pin at the joint's position when it was made: the point is always stored.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from aohm.errors import AohmError

_NAME = re.compile(r"^[^\s#]+$")


class PinError(AohmError):
    """A pin the film cannot take: a joint the figure lacks, a range outside the film, ..."""


@dataclass(frozen=True, eq=False)
class Pin:
    joint: str  # a joint name of the figure
    first: int  # 1-based, inclusive
    last: int
    at: tuple | None  # (x, y, z) world cm (None for a release)
    blend: int = 0  # frames either side over which the pin is taken up / let go
    #: a release: stage 2 does not hold this joint's limb as a contact in the gaps inside the
    #: range (the inbetweener's automatic contact, let go by the animator); nothing is pinned
    release: bool = False

    def with_(self, **kw) -> Pin:
        return replace(self, **kw)

    def same(self, other: Pin) -> bool:
        return (
            (self.joint, self.first, self.last, self.blend, self.release)
            == (other.joint, other.first, other.last, other.blend, other.release)
            and (self.at is None) == (other.at is None)
            and (self.at is None or np.array_equal(np.asarray(self.at, float), np.asarray(other.at, float)))
        )

    @property
    def point(self) -> np.ndarray:
        return np.asarray(self.at, float)

    @property
    def span(self) -> tuple[int, int]:
        """0-based frames (start, stop) the pin may change, blend included (unclipped)."""
        return self.first - 1 - self.blend, self.last + self.blend

    def weight(self, rows: np.ndarray) -> np.ndarray:
        """(R,) how much the pin holds at 0-based frames ``rows``: 1 over its range, the cosine
        ease ½(1 + cos(π d / (blend + 1))) d frames outside it, 0 further out."""
        f = np.asarray(rows) + 1
        d = np.maximum(self.first - f, f - self.last).clip(min=0)
        w = 0.5 * (1.0 + np.cos(np.pi * d / (self.blend + 1)))
        w[d > self.blend] = 0.0
        w[d == 0] = 1.0
        return w

    def label(self) -> str:
        if self.release:
            return f"{self.joint} released frames {self.first}-{self.last}"
        assert self.at is not None  # a pin that is not a release has its point
        x, y, z = (float(v) for v in self.at)
        blend = f", blend {self.blend}" if self.blend else ""
        return f"{self.joint} frames {self.first}-{self.last} at ({x:.6g}, {y:.6g}, {z:.6g}){blend}"


def check_joint(skeleton, joint) -> str:
    if not isinstance(joint, str) or joint not in skeleton.index:
        raise PinError(f"the figure has no joint {joint!r} to pin")
    if skeleton.parents[skeleton.index[joint]] < 0:
        raise PinError(f"{joint} is the figure's root: move the body instead of pinning it")
    return joint


def check_point(at) -> tuple:
    try:
        p = tuple(float(x) for x in at)
    except (TypeError, ValueError):
        raise PinError(f"a pin's point is three numbers (x y z, cm), not {at!r}") from None
    if len(p) != 3 or not all(math.isfinite(x) for x in p):
        raise PinError(f"a pin's point is three finite numbers (x y z, cm), not {at!r}")
    return p


def check_range(first, last, blend, n_frames: int) -> tuple[int, int, int]:
    try:
        first, last, blend = int(first), int(last), int(blend)
    except (TypeError, ValueError):
        raise PinError("a pin's frames and blend are whole numbers") from None
    if not (1 <= first <= last <= n_frames):
        raise PinError(f"pin frames {first} to {last} are outside the film (frames 1 to {n_frames})")
    if blend < 0:
        raise PinError(f"a pin's blend is 0 frames or more, not {blend}")
    return first, last, blend


def make(skeleton, n_frames: int, joint, first, last, at, blend=0) -> Pin:
    """A checked pin (PinError naming what is wrong)."""
    first, last, blend = check_range(first, last, blend, n_frames)
    return Pin(check_joint(skeleton, joint), first, last, check_point(at), blend)


def make_release(skeleton, n_frames: int, joint, first, last) -> Pin:
    """A checked release of ``joint``'s automatic contact over frames ``first``..``last``."""
    first, last, _ = check_range(first, last, 0, n_frames)
    return Pin(check_joint(skeleton, joint), first, last, None, 0, release=True)


def find(pins, joint: str, frame: int | None = None) -> int:
    """Index of the pin on ``joint`` (covering 1-based ``frame`` when given), or a PinError
    listing the pins there are."""
    for i, pin in enumerate(pins or ()):
        if pin.joint == joint and (frame is None or pin.first <= frame <= pin.last):
            return i
    there = "; ".join(p.label() for p in pins or ()) or "none"
    where = "" if frame is None else f" at frame {frame}"
    raise PinError(f"no pin on {joint}{where} (the film's pins: {there})")


def overlapping(pins, joint: str, first: int, last: int) -> Pin | None:
    """A pin of ``joint`` whose range meets [first, last], or None: one joint has one pin at a time."""
    for pin in pins or ():
        if pin.joint == joint and pin.first <= last and first <= pin.last:
            return pin
    return None


def span_mask(pins, n: int) -> np.ndarray:
    """(n,) bool: frames any pin may change."""
    out = np.zeros(n, bool)
    for pin in pins or ():
        a, b = pin.span
        out[max(a, 0) : max(min(b, n), 0)] = True
    return out


def shifted(pins, at: int, by: int):
    """The pins after ``by`` frames were inserted at 0-based frame ``at`` (by > 0) or -by
    frames deleted from ``at`` on: their ranges move with the frames (a pin whose frames are
    all deleted goes)."""
    if not pins:
        return pins
    out = []
    for pin in pins:

        def move(f0):
            if by > 0:
                return f0 + by if f0 >= at else f0
            return max(at, f0 + by) if f0 >= at else f0

        a0, b0 = pin.first - 1, pin.last - 1
        if by < 0 and at <= a0 and b0 < at - by:
            continue  # every frame of the pin deleted
        first = move(a0) + 1
        last = (move(b0) if not (by < 0 and at <= b0 < at - by) else at - 1) + 1
        if last < first:
            continue
        out.append(pin.with_(first=first, last=last))
    return tuple(out) or None


def retimed(pins, old_keys, new_keys, n_frames: int):
    """The pins after the gaps between keys ``old_keys`` (0-based, ascending) were stretched to
    ``new_keys`` (a retime): their ends move as a layer's do (``aohm.model.layers.retime_map``:
    a frame a third of the way through its gap stays a third of the way through)."""
    if not pins:
        return pins
    from aohm.model.layers import retime_map

    move = retime_map(old_keys, new_keys, n_frames)
    out = []
    for pin in pins:
        first, last = move(pin.first - 1) + 1, move(pin.last - 1) + 1
        out.append(pin.with_(first=first, last=max(first, last)))
    return tuple(out)
