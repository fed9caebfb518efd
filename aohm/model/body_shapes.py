"""Segment boxes for a figure that brings no seg.file (a capture): sizes that look like a body.

The default figure's boxes (data/seg.file) are the model. Its limbs are about a third as thick
as they are long (upper arm 0.29, forearm 0.27, thigh 0.35, shin 0.26, clavicle 0.31 of the
segment's length), a hand is 0.16 × 0.42 of its length, a foot 0.53 × 0.47 (drawn along its
segment here; the default figure's own is placed from heel to toe); the trunk is as wide as a
fraction of the figure's height (0.171 H at the waist to 0.194 H at the chest, 0.10 – 0.11 H
deep), the throat 0.063 H, the head 0.091 × 0.114 H. A capture's joints are sorted into
those parts by structure, not by names:

- the trunk is the chain from the root to the joint whose segment reaches highest; its last
  joint is the head; trunk segments whose middle is above the shoulders are the throat;
- a still root holding the body through sliding hips (a game-engine capture) is no part of
  the body: its segment to the hips is drawn as a thin rod, and the body is sorted from the
  hips down (``aohm.model.skeleton.body_hub``);
- every other branch is a limb: an arm when it leaves the trunk in its upper part, a leg
  otherwise. Along a limb's main chain (each joint's axis child) the two consecutive segments
  longest together are its upper and lower part; segments before them are clavicles, the one
  after is the hand or foot, those beyond it and side branches (toes, fingers) digits.
"""

from __future__ import annotations

import numpy as np

from aohm.model.skeleton import Skeleton, body_hub

#: (width, depth) as fractions of the segment's length (the default figure's seg.file).
LIMB = {
    "clavicle": (0.31, 0.31),
    "upper arm": (0.29, 0.29),
    "forearm": (0.27, 0.27),
    "hand": (0.16, 0.42),
    "thigh": (0.35, 0.35),
    "shin": (0.26, 0.26),
    "foot": (0.53, 0.47),
    "digit": (0.3, 0.3),
}
#: (width, depth) as fractions of the figure's height.
TRUNK = {"waist": (0.171, 0.103), "chest": (0.194, 0.109), "throat": (0.063, 0.063), "head": (0.091, 0.114)}
#: No box thinner than this fraction of the height (an end site a few mm long stays visible).
THINNEST = 0.004
#: ... and none thinner than this (cm): a figure of no height (a one-joint capture) still gets
#: boxes the seg.file reader takes back, which refuses a width or depth of 0 (the round trip of every accepted input)
THINNEST_CM = 0.01


def _subtree(sk: Skeleton, j: int) -> list[int]:
    out, stack = [], [j]
    while stack:
        k = stack.pop()
        out.append(k)
        stack.extend(sk.children[k])
    return out


def body_parts(sk: Skeleton) -> list[str]:
    """Per joint, the part of the body its segment is (a key of LIMB or TRUNK)."""
    n = len(sk)
    ends = sk.segment_ends
    ys = np.concatenate([sk.rest_positions[:, 1], ends[:, 1]])
    head = int(np.argmax(np.maximum(ends[:, 1], sk.rest_positions[:, 1])))
    hub = body_hub(sk)
    trunk = sk.chain(sk.names[head])
    holders = trunk[: trunk.index(hub)] if hub in trunk else []
    trunk = trunk[len(holders) :]
    on_trunk = np.zeros(n, bool)
    on_trunk[trunk] = True
    root_y, floor_y = sk.rest_positions[hub, 1], float(ys.min())
    parts = ["digit"] * n
    branch = -1  # the highest trunk joint an arm leaves from
    for t in trunk:
        for first in sk.children[t]:
            if on_trunk[first] or t == head:
                continue  # branches of the head (eyes, its end joint) stay digits
            sub = _subtree(sk, first)
            # a leg reaches down towards the floor; an arm, hanging or held out, does not
            arm = min(sk.rest_positions[sub, 1].min(), ends[sub, 1].min()) > root_y - 0.5 * (root_y - floor_y)
            chain = [first]
            while sk.axis_child[chain[-1]] >= 0 and len(sk.children[chain[-1]]):
                chain.append(int(sk.axis_child[chain[-1]]))
            lengths = sk.segment_lengths[chain]
            pair = int(np.argmax(lengths[:-1] + lengths[1:])) if len(chain) >= 2 else 0
            names = ("upper arm", "forearm", "hand") if arm else ("thigh", "shin", "foot")
            for k, j in enumerate(chain):
                # before the long pair: clavicles; after the hand or foot: toes, finger joints
                parts[j] = ("clavicle" if arm else "thigh") if k < pair else names[min(k - pair, 2)]
            if arm:
                branch = max(branch, trunk.index(t))
    h = sk.height
    for i, t in enumerate(trunk):
        if t == head:
            parts[t] = "head"
        elif branch >= 0 and (i > branch or (i == branch and sk.segment_lengths[t] < 0.06 * h)):
            parts[t] = "throat"  # above where the arms leave (the default's THROAT: 0.04 H)
        else:
            top = sk.rest_positions[trunk[branch], 1] if branch >= 0 else root_y + 0.6 * (ys.max() - root_y)
            mid = 0.5 * (sk.rest_positions[t, 1] + ends[t, 1])
            parts[t] = "chest" if mid > 0.5 * (root_y + top) else "waist"
    for t in holders:
        parts[t] = "holder"
    return parts


def body_shapes(sk: Skeleton) -> np.ndarray:
    """(J, 2) box width and depth (cm) for every joint's segment, by :func:`body_parts`."""
    h = sk.height
    out = np.empty((len(sk), 2))
    for j, part in enumerate(body_parts(sk)):
        if part == "holder":
            out[j] = 0.0  # a rod: the thinnest box
        elif part in TRUNK:
            out[j] = np.multiply(TRUNK[part], h)
        else:
            out[j] = np.multiply(LIMB[part], sk.segment_lengths[j])
    return np.maximum(out, max(THINNEST * h, THINNEST_CM))
