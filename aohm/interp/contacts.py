"""Hands and feet as contacts: what stage 2 may hold still, and how to name it.

A contact candidate is the end of a limb — a foot (``aohm.interp.legs``: the two legs found by
structure) or a hand (the end of an analytic shoulder–elbow–wrist limb). The head's end and
other end sites are not candidates: holding the top of the head still because it happens to be
where it was (the thesis's rule taken literally) is not what an animator means.

A candidate whose end is within a tolerance (default 1 cm) at both keys of a gap is a *held
contact* in that gap. Sides come from the rest pose: +X is the figure's left (docs/design.md).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from aohm.interp.legs import Leg, leg_of_effector, legs
from aohm.model.skeleton import Skeleton


@dataclass(frozen=True)
class Contact:
    name: str  # "left foot", "right hand", or the end site's name when no side is found
    limb: Leg  # the limb that holds it (effector, hip/shoulder, knee/elbow, ankle/wrist)
    foot: bool

    @property
    def effector(self) -> int:
        return self.limb.effector


_CONTACTS: "weakref.WeakKeyDictionary[Skeleton, tuple]" = weakref.WeakKeyDictionary()


def _sides(sk: Skeleton, effectors: list[int], part: str) -> list[str]:
    """Names of two effectors by their side (+X is the figure's left), else their end names."""
    ends = sk.rest_positions[sk.effector_joints[effectors]] + sk.effector_offsets[effectors]
    if len(effectors) == 2 and abs(ends[0, 0] - ends[1, 0]) > 1e-6:
        left = 0 if ends[0, 0] > ends[1, 0] else 1
        return [f"left {part}" if i == left else f"right {part}" for i in range(2)]
    return [f"{sk.effector_names[e]} ({part})" for e in effectors]


def contacts(skeleton: Skeleton) -> tuple[Contact, ...]:
    """The figure's contact candidates: its feet, then its hands."""
    if skeleton not in _CONTACTS:
        _CONTACTS[skeleton] = _find(skeleton)
    return _CONTACTS[skeleton]


def _find(sk: Skeleton) -> tuple[Contact, ...]:
    out: list[Contact] = []
    pair = legs(sk)
    feet = [] if pair is None else list(pair)
    for leg, name in zip(feet, _sides(sk, [f.effector for f in feet], "foot")):
        out.append(Contact(name, leg, True))
    used = {leg.effector for leg in feet}
    hands = []
    for e in range(len(sk.effector_names)):
        if e in used:
            continue
        limb = leg_of_effector(sk, e)
        if limb is not None and limb.analytic and limb.end == sk.effector_joints[e]:
            hands.append(limb)
    for limb, name in zip(hands, _sides(sk, [h.effector for h in hands], "hand")):
        out.append(Contact(name, limb, False))
    return tuple(out)


def held(key_effectors: np.ndarray, cands: tuple[Contact, ...], tolerance: float) -> np.ndarray:
    """(G, C) bool: which candidates are within ``tolerance`` cm at both keys of each gap."""
    if not cands:
        return np.zeros((max(len(key_effectors) - 1, 0), 0), bool)
    e = np.array([c.effector for c in cands])
    p = key_effectors[:, e]
    return np.linalg.norm(p[1:] - p[:-1], axis=-1) <= tolerance


def describe(names: list[str]) -> str:
    """'both feet held', 'left foot held', 'both feet and the right hand held', ..."""
    feet = [n for n in names if n.endswith("foot")]
    others = [n for n in names if not n.endswith("foot")]
    parts = []
    if len(feet) == 2:
        parts.append("both feet")
    else:
        parts += feet
    if len(others) == 2 and all(n.endswith("hand") for n in others):
        parts.append("both hands")
    else:
        parts += others
    if not parts:
        return "nothing held"
    text = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    return text + " held"


__all__ = ["Contact", "contacts", "held", "describe"]
