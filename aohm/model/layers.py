"""Animation layers: edits that stay edits.

A layer is a named object over a frame range [first, last] that blends in and out over
``falloff`` frames either side, with a weight in [0, 1], a blend mode and mute / solo
switches. It holds keys of its own:

- an *additive* layer's key holds, per joint it moves, a rotation offset in that joint's own
  frame (a rotation vector, degrees: axis × angle), composed after the joint's base rotation
  (R = R_base · ΔR^w), and an offset of the root's translation (cm, added);
- an *override* layer's key holds the joints' states (θ, φ, ψ) and the root's position, which
  replace the base's with the weight (the shortest rotation from the base towards them).

Between its keys a layer's values go linearly; before its first key and after its last they
hold. Layers act in their order, after the base keys' evaluation (``aohm.interp.live``); the
film's frames (what every view, the renderer, BVH export and ``aohm check`` read) are the
result. The base — the keys as the animator keyed them and their inbetweens — is kept beside
them (``Film.base_roots``, ``Film.base_angles``), so removing a layer gives the film back as
it was. Layers do not move sliding joints (a capture's ``shifts``). The composition is
``aohm.interp.layers``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace

import numpy as np

from aohm.errors import AohmError

BLENDS = ("additive", "override")
_NAME = re.compile(r"^[^\s#]+$")


class LayerError(AohmError):
    """A layer name, weight or range the film cannot take."""


@dataclass(frozen=True, eq=False)
class Layer:
    name: str
    first: int  # 1-based, inclusive
    last: int
    falloff: int = 0
    weight: float = 1.0
    blend: str = "additive"
    mute: bool = False
    solo: bool = False
    #: 0-based frames of the layer's keys, ascending (K,)
    key_frames: np.ndarray = field(default_factory=lambda: np.zeros(0, int))
    #: (K, J, 3): additive: rotation vectors (degrees) in each joint's own frame; override: states
    values: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 3)))
    #: (K, 3): additive: root translation offsets (cm); override: root positions
    roots: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    #: (J,) bool: the joints the layer moves
    joints: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    #: does the layer move the root's translation?
    root: bool = False

    def with_(self, **kw) -> Layer:
        return replace(self, **kw)

    def same(self, other: Layer) -> bool:
        """Equal in every setting and key, to the bit."""
        plain = ("name", "first", "last", "falloff", "weight", "blend", "mute", "solo", "root")
        return all(getattr(self, a) == getattr(other, a) for a in plain) and all(
            np.array_equal(getattr(self, a), getattr(other, a)) for a in ("key_frames", "values", "roots", "joints")
        )

    @property
    def span(self) -> tuple[int, int]:
        """0-based frames (start, stop) the layer may change, falloff included (unclipped)."""
        return self.first - 1 - self.falloff, self.last + self.falloff

    def envelope(self, rows: np.ndarray) -> np.ndarray:
        """(R,) the layer's weight at 0-based frames ``rows``: ``weight`` over its range, the
        cosine ease ½(1 + cos(π d / (falloff + 1))) d frames outside it (C1 where it begins
        and ends, as ``aohm.motion.layer``), 0 further out."""
        f = np.asarray(rows) + 1
        d = np.maximum(self.first - f, f - self.last).clip(min=0)
        w = 0.5 * (1.0 + np.cos(np.pi * d / (self.falloff + 1)))
        w[d > self.falloff] = 0.0
        w[d == 0] = 1.0
        return w * self.weight

    def values_at(self, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The layer's (values (R, J, 3), roots (R, 3)) at 0-based frames ``rows``: linear
        between its keys, held before the first and after the last."""
        rows = np.asarray(rows)
        kf = self.key_frames
        if len(kf) == 1:
            return (
                np.broadcast_to(self.values[0], (len(rows),) + self.values.shape[1:]),
                np.broadcast_to(self.roots[0], (len(rows), 3)),
            )
        g = np.clip(np.searchsorted(kf, rows, side="right") - 1, 0, len(kf) - 2)
        a, b = kf[g], kf[g + 1]
        u = np.clip((rows - a) / (b - a), 0.0, 1.0)
        vals = self.values[g] + u[:, None, None] * (self.values[g + 1] - self.values[g])
        roots = self.roots[g] + u[:, None] * (self.roots[g + 1] - self.roots[g])
        exact = u == 0.0
        vals[exact], roots[exact] = self.values[g[exact]], self.roots[g[exact]]
        one = u == 1.0
        vals[one], roots[one] = self.values[g[one] + 1], self.roots[g[one] + 1]
        return vals, roots


def check_name(name) -> str:
    if not isinstance(name, str) or not _NAME.match(name):
        raise LayerError(f"a layer name is one word without spaces or '#', not {name!r}")
    return name


def check_weight(weight) -> float:
    try:
        w = float(weight)
    except (TypeError, ValueError):
        raise LayerError(f"a layer's weight is a number from 0 to 1, not {weight!r}") from None
    if not (math.isfinite(w) and 0.0 <= w <= 1.0):
        raise LayerError(f"a layer's weight is a number from 0 to 1, not {weight!r}")
    return w


def check_blend(blend) -> str:
    if blend not in BLENDS:
        raise LayerError(f"a layer blends {' or '.join(BLENDS)}, not {blend!r}")
    return blend


def playing(layers) -> list[Layer]:
    """The layers that act, in order: not muted, and soloed when any layer is soloed."""
    layers = list(layers or ())
    solo = any(lay.solo and not lay.mute for lay in layers)
    return [lay for lay in layers if not lay.mute and (lay.solo or not solo)]


def find(layers, name: str) -> int:
    """Index of the layer called ``name``, or a LayerError naming the layers there are."""
    for i, lay in enumerate(layers or ()):
        if lay.name == name:
            return i
    there = ", ".join(lay.name for lay in layers or ()) or "none"
    raise LayerError(f"no layer called {name!r} (the film's layers: {there})")


def span_union(layers, n: int) -> np.ndarray:
    """(n,) bool: frames any of ``layers`` may change (muted or not)."""
    out = np.zeros(n, bool)
    for lay in layers or ():
        a, b = lay.span
        out[max(a, 0) : max(min(b, n), 0)] = True
    return out


def shifted(layers, at: int, by: int):
    """The layers after ``by`` frames were inserted at 0-based frame ``at`` (by > 0) or -by
    frames deleted from ``at`` on: their ranges and keys move with the frames after ``at``
    (a key on a deleted frame goes; a layer left with no key or no range goes)."""
    if not layers:
        return layers
    out = []
    for lay in layers:

        def move(f0):  # 0-based frame
            if by > 0:
                return f0 + by if f0 >= at else f0
            return max(at, f0 + by) if f0 >= at else f0

        first, last = move(lay.first - 1) + 1, move(lay.last - 1) + 1
        if by < 0 and last < first:
            continue
        kf = lay.key_frames
        keep = np.ones(len(kf), bool) if by > 0 else ~((kf >= at) & (kf < at - by))
        if not keep.any():
            continue
        frames = np.array([move(int(f)) for f in kf[keep]], int)
        out.append(
            lay.with_(
                first=first, last=max(last, first), key_frames=frames, values=lay.values[keep], roots=lay.roots[keep]
            )
        )
    return tuple(out) or None


def retime_map(old_keys, new_keys, n_frames: int):
    """The 0-based frame a frame ``f0`` goes to when the gaps between keys ``old_keys`` (0-based,
    ascending) are stretched to ``new_keys`` (a retime, INTER-POL at another spacing): a frame a
    third of the way through its gap stays a third of the way through (rounded), frames before
    the first key and after the last move with it; clipped to the film."""
    old_keys, new_keys = np.asarray(old_keys, float), np.asarray(new_keys, float)

    def move(f0) -> int:
        if not len(old_keys):
            return int(np.clip(f0, 0, n_frames - 1))
        to = np.interp(f0, old_keys, new_keys, left=np.nan, right=np.nan)
        if np.isnan(to):
            to = f0 + (new_keys[0] - old_keys[0] if f0 < old_keys[0] else new_keys[-1] - old_keys[-1])
        return int(np.clip(np.rint(to), 0, n_frames - 1))

    return move


def retimed(layers, old_keys, new_keys, n_frames: int):
    """The layers after a retime (``retime_map``): their ranges and keys move with the frames
    (two keys that land on one frame: the later is kept); the falloff stays."""
    if not layers:
        return layers
    move = retime_map(old_keys, new_keys, n_frames)
    out = []
    for lay in layers:
        first, last = move(lay.first - 1) + 1, move(lay.last - 1) + 1
        frames = np.array([move(int(f)) for f in lay.key_frames], int)
        keep = np.r_[frames[1:] != frames[:-1], True] if len(frames) else np.zeros(0, bool)
        out.append(
            lay.with_(
                first=first,
                last=max(first, last),
                key_frames=frames[keep],
                values=lay.values[keep],
                roots=lay.roots[keep],
            )
        )
    return tuple(out)
