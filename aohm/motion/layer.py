"""A pose edit as a layer over a range of frames, blending in and out.

On a dense film (a capture: every frame a key) changing one frame makes it pop. A layer
takes what the edit changed at one frame — the offset of every joint parameter (θ, φ, ψ; the
short way round for periodic ones) and of the root translation — and adds it to every frame
of a range [A, B] in full, and over ``falloff`` frames either side with a weight that eases
from 0 to 1,

    w(d) = ½ · (1 + cos(π · d / (falloff + 1)))      d = frames outside the range (1 … falloff)

so the motion stays C1 where the layer starts and ends (w and its slope are 0 there and
reach 1 with zero slope at the range). Offsets are added in joint-parameter space — the
parameters the animator edits (thesis level 1) — and states a layer pushes outside a joint
limit are brought back to the nearest allowed state (``aohm.interp.limits``) and reported.
Every frame the layer changed becomes a key-frame, so inbetweening keeps the edit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.errors import AohmError
from aohm.interp.limits import bring_inside
from aohm.model.film import Film
from aohm.model.pose import Pose, wrapped_dofs
from aohm.model.rotation import wrap_degrees


class LayerError(AohmError):
    """A range or falloff the film cannot take."""


@dataclass
class Layered:
    film: Film
    weights: np.ndarray  # (F,) the weight the offset was added with, per frame
    corrected: list[tuple[int, str]]  # (frame 1-based, joint) brought back inside a limit

    @property
    def changed_frames(self) -> list[int]:
        return [int(i) + 1 for i in np.flatnonzero(self.weights > 0)]


def falloff_weights(n_frames: int, first: int, last: int, falloff: int) -> np.ndarray:
    """(F,) weights: 1 on frames first..last (1-based, inclusive), the cosine ease over
    ``falloff`` frames either side, 0 elsewhere."""
    f = np.arange(1, n_frames + 1)
    d = np.maximum(first - f, f - last).clip(min=0)
    w = 0.5 * (1.0 + np.cos(np.pi * d / (falloff + 1)))
    w[d > falloff] = 0.0
    return w


def check_range(film: Film, first, last, falloff) -> tuple[int, int, int]:
    n = len(film)
    for name, v in (("range start", first), ("range end", last), ("falloff", falloff)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise LayerError(f"{name} must be a whole number, not {v!r}")
    if not (1 <= first <= last <= n):
        raise LayerError(f"range {first} to {last} is outside the film (frames 1 to {n}, start ≤ end)")
    if falloff < 0:
        raise LayerError(f"falloff must be 0 or more frames, not {falloff}")
    return int(first), int(last), int(falloff)


def layer_edit(film: Film, before: Pose, after: Pose, first: int, last: int, falloff: int) -> Layered:
    """``film`` with the change from ``before`` to ``after`` (one pose edit) layered over
    frames first..last, blending over ``falloff`` frames either side. ``film`` is unchanged."""
    first, last, falloff = check_range(film, first, last, falloff)
    sk = film.skeleton
    delta = np.asarray(after.angles, float) - np.asarray(before.angles, float)
    wrapped = wrapped_dofs(sk)
    delta = np.where(wrapped, wrap_degrees(delta), delta)  # the short way round
    root_delta = np.asarray(after.root, float) - np.asarray(before.root, float)
    w = falloff_weights(len(film), first, last, falloff)
    hit = np.flatnonzero(w > 0)
    out = film.copy()
    states = film.angles[hit] + w[hit, None, None] * delta
    anchors = film.angles[hit].copy()
    # only the joints the edit moved are checked: the others keep the film's own states
    untouched = ~(np.abs(delta) > 0).any(axis=1)
    corrected = bring_inside(sk, states, anchors, known=np.broadcast_to(untouched, states.shape[:2]))
    out.angles[hit] = states
    out.roots[hit] = film.roots[hit] + w[hit, None] * root_delta
    moved = (np.abs(delta).max(initial=0.0) > 0) or (np.abs(root_delta).max(initial=0.0) > 0)
    if moved:
        out.keys[hit] = True
        out.joint_keys[hit] = False
        out.baked[hit] = False
        out.mark(int(hit[0]), int(hit[-1]) + 1)  # the gaps beside the layered keys follow them
    rows, joints = np.nonzero(corrected)
    return Layered(
        out, w if moved else np.zeros_like(w), [(int(hit[r]) + 1, sk.names[j]) for r, j in zip(rows, joints)]
    )
