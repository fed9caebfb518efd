"""The channels a curve editor draws: one per joint and degree of freedom (θ, φ, ψ, the thesis's
joint parameters) and the body's x, y, z, with the values as drawn, the keys that shape them and
the joint limits as a band.

A channel is named ``JOINT axis``. The axis word comes from :data:`axis_names` — today the
thesis's θ / φ / ψ; a figure whose joints read in anatomical terms (flexion, abduction,
rotation) hands its own names in there, and every label, tooltip and readout follows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.model.limits import DOF_NAMES
from aohm.model.pose import wrapped_dofs

ROOT_LABELS = ("x", "y", "z")
BODY = None  # the ``joint`` of the body's position channels


def thesis_axis_names(skeleton, joint: int) -> tuple[str, str, str]:
    """The joint's axis words: θ, φ, ψ (thesis section 2.2)."""
    return DOF_NAMES


#: ``f(skeleton, joint) -> (word for θ, word for φ, word for ψ)``: how channels are named
axis_names = thesis_axis_names


@dataclass(frozen=True)
class ChannelId:
    """Which channel: ``joint`` (None: the body's position) and ``dof`` (θ φ ψ or x y z)."""

    joint: int | None
    dof: int


@dataclass
class Channel:
    id: ChannelId
    label: str
    values: np.ndarray  # (F,) as drawn (φ, ψ unwrapped)
    unit: str
    band: tuple | None = None  # (lo, hi) constant, or "polygon" (θ under a limit patch)

    @property
    def joint(self):
        return self.id.joint

    @property
    def dof(self):
        return self.id.dof


def all_channels(skeleton) -> list[ChannelId]:
    """Every channel of the figure, the body first, then each joint's free degrees of freedom."""
    out = [ChannelId(BODY, k) for k in range(3)]
    for j in range(len(skeleton)):
        out += [ChannelId(j, k) for k in range(3) if skeleton.free[j, k]]
    return out


def joint_channels(skeleton, joint: int) -> list[ChannelId]:
    return [ChannelId(joint, k) for k in range(3) if skeleton.free[joint, k]]


def label_of(skeleton, cid: ChannelId) -> str:
    if cid.joint is BODY:
        return f"body {ROOT_LABELS[cid.dof]}"
    return f"{skeleton.names[cid.joint]} {axis_names(skeleton, cid.joint)[cid.dof]}"


def channel(film, cid: ChannelId) -> Channel:
    """The channel's values over the film: φ and ψ without a range unwrapped, so a turn past
    ±180° is no jump; its limit band (a θ under a spherical polygon: ``"polygon"``)."""
    sk = film.skeleton
    if cid.joint is BODY:
        return Channel(cid, label_of(sk, cid), film.roots[:, cid.dof], "cm")
    j, k = cid.joint, cid.dof
    v = film.angles[:, j, k]
    if wrapped_dofs(sk)[j][k] and k > 0 and len(v):
        v = np.degrees(np.unwrap(np.radians(v)))
    lim = sk.limits[j]
    rng = lim.ranges[k]
    band = (rng.lo, rng.hi) if rng is not None else None
    if k == 0 and band is None and lim.polygon is not None:
        band = "polygon"
    return Channel(cid, label_of(sk, cid), v, "°", band)


def key_rows(film, cid: ChannelId) -> np.ndarray:
    """0-based frames of the keys that shape the channel: whole keys and its joint's own (the
    body's position: the root joint's)."""
    return np.flatnonzero(film.keys | film.joint_keys[:, 0 if cid.joint is BODY else cid.joint])


#: a hue per axis (θ / x red, φ / y green, ψ / z blue, as a graph editor's X Y Z)
AXIS_HUES = (0, 120, 210)


def colour_of(cid: ChannelId):
    """(h, s, v) of a channel: its axis's hue, shifted per joint so two joints' θ differ (the
    same joint keeps its colours whatever else is shown); the body's paler."""
    if cid.joint is BODY:
        return AXIS_HUES[cid.dof], 90, 235
    return (AXIS_HUES[cid.dof] + 29 * (cid.joint % 4) - 29) % 360, 170, 255
