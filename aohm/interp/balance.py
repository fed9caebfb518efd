"""The centre of mass, the support polygon and balance.

**Segment masses** come from de Leva (1996), "Adjustments to Zatsiorsky–Seluyanov's segment
inertia parameters", J. Biomechanics 29(9), the male values: mass as a fraction of the body's,
centre of mass as a fraction of the segment's length from its first (proximal) end.

    head (vertex – C7)             6.94 %   50.02 % from the vertex
    upper trunk (suprasternale – xiphoid)   15.96 %   29.99 %
    middle trunk (xiphoid – omphalion)      16.33 %   45.02 %
    lower trunk (omphalion – mid-hip)       11.17 %   61.15 %
    upper arm (shoulder – elbow)   2.71 %   57.72 %
    forearm (elbow – wrist)        1.62 %   45.74 %
    hand (wrist – 3rd metacarpal)  0.61 %   79.00 %
    thigh (hip – knee)            14.16 %   40.95 %
    shank (knee – ankle)           4.33 %   43.95 %
    foot (heel – toe tip)          1.37 %   44.15 %

The three trunk parts are 170.7, 215.5 and 145.7 mm long in de Leva's table (suprasternale to
mid-hip, 531.9 mm), so they are placed by those fractions of the figure's own trunk.

**The mapping to a figure** is by structure (``aohm.model.body_shapes.body_parts``), so a
capture's figure is mapped like the default one:

* the trunk runs from the mid-hip (the middle of the thigh joints) up the trunk chain to the
  joint the arms leave from (the default figure: WAIST, UPPERTORSO, THROAT); the three trunk
  parts lie on that line by the fractions above (so they bend with it);
* the head runs from that joint up to the head's end (THROAT, NECK, NECK.end);
* each limb segment is its part: upper arm (SHOULDER → ELBOW), forearm, hand (WRIST → its end,
  taken as the 3rd metacarpal), thigh, shank, foot (ANKLE → toe: the figure has no heel, so the
  ankle stands for it); clavicles, digits and a capture's holder carry no mass of their own (the
  upper trunk and the hands and feet include them; a capture's finger or toe joints past the hand
  or foot along its chain are part of it).

Every mass point is then a fixed blend of two joint (or end) positions, so the whole-body centre
of mass is one fixed linear combination of the figure's points: :func:`com_weights` works it
out once per figure, :func:`centre_of_mass` is a matrix product over any number of frames.

**Support.** The support polygon is the convex hull, on the floor, of what touches it: a foot
whose lowest point is on the floor (within :data:`aohm.kinematics.support.ON_FLOOR`) stands on
the strip from its heel (:data:`HEEL` of the foot's length behind the ankle's floor point: the
figure's foot starts at the ankle) to its toe when it is flat (the ankle no higher than at rest,
plus the tolerance), on its toe when it is not, either as wide as the foot's box; any joint
centre within the tolerance plus half the thickness of its segment or its parent's (it ends
that one), or end-effector within the tolerance, is a point (a kneeling knee and shin). The
**balance** of a frame is the signed distance (cm) of the centre of mass's floor point from
that polygon: positive outside, negative inside, NaN with no support.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from aohm.interp.legs import legs as find_legs
from aohm.kinematics.fk import Posed, forward
from aohm.kinematics.support import FLOOR, ON_FLOOR
from aohm.model.body_shapes import body_parts
from aohm.model.skeleton import Skeleton

UP = 1

#: de Leva (1996), male: part -> (fraction of body mass, centre of mass from the first end).
DE_LEVA = {
    "head": (0.0694, 0.5002),
    "upper trunk": (0.1596, 0.2999),
    "middle trunk": (0.1633, 0.4502),
    "lower trunk": (0.1117, 0.6115),
    "upper arm": (0.0271, 0.5772),
    "forearm": (0.0162, 0.4574),
    "hand": (0.0061, 0.7900),
    "thigh": (0.1416, 0.4095),
    "shin": (0.0433, 0.4395),
    "foot": (0.0137, 0.4415),
}
#: de Leva's trunk parts (mm): suprasternale–xiphoid, xiphoid–omphalion, omphalion–mid-hip.
TRUNK_LENGTHS = (170.7, 215.5, 145.7)
#: Points of the figure: joints 0..J-1, then end-effectors J..J+E-1 (as ``pose_points``).


@dataclass(frozen=True)
class MassModel:
    """A figure's mass points: ``weights`` (J + E,) so that com = weights @ points (they sum to 1);
    ``parts``: (name, mass fraction, point a, point b, fraction) for the docs and tests."""

    weights: np.ndarray
    parts: tuple


_MODELS: "weakref.WeakKeyDictionary[Skeleton, MassModel]" = weakref.WeakKeyDictionary()


def mass_model(sk: Skeleton) -> MassModel:
    if sk not in _MODELS:
        _MODELS[sk] = _build(sk)
    return _MODELS[sk]


def com_weights(sk: Skeleton) -> np.ndarray:
    """(J + E,) the weights of the figure's points in its centre of mass."""
    return mass_model(sk).weights


def _end(sk: Skeleton, j: int) -> int:
    """The point where joint j's segment ends: its axis child, else its end-effector, else itself."""
    if sk.axis_child[j] >= 0:
        return int(sk.axis_child[j])
    ends = [e for e, ej in enumerate(sk.effector_joints) if int(ej) == j]
    return len(sk) + ends[0] if ends else j


def _rest_points(sk: Skeleton) -> np.ndarray:
    eff = sk.rest_positions[sk.effector_joints] + sk.effector_offsets
    return np.concatenate([sk.rest_positions, eff.reshape(-1, 3)])


def _on_line(line: list, rest: np.ndarray, s: float):
    """(a, b, t): the point at arc length fraction s along the polyline of point indices ``line``
    (rest lengths: segments are rigid) as the blend (1 - t)·a + t·b of two of its points."""
    seg = np.linalg.norm(np.diff(rest[line], axis=0), axis=1)
    total = seg.sum()
    if total <= 0:
        return line[0], line[0], 0.0
    d = np.clip(s, 0.0, 1.0) * total
    acc = 0.0
    for i, length in enumerate(seg):
        if d <= acc + length or i == len(seg) - 1:
            return line[i], line[i + 1], float((d - acc) / length) if length > 0 else 0.0
        acc += length
    return line[-2], line[-1], 1.0


def _build(sk: Skeleton) -> MassModel:
    n = len(sk)
    parts = body_parts(sk)
    rest = _rest_points(sk)
    npts = len(rest)
    w = np.zeros(npts)
    listed = []

    def add(name, mass, a, b, t):
        w[a] += mass * (1.0 - t)
        w[b] += mass * t
        listed.append((name, mass, a, b, t))

    trunk = [j for j in range(n) if parts[j] in ("waist", "chest", "throat", "head")]
    head = next((j for j in trunk if parts[j] == "head"), None)
    chain = sk.chain(sk.names[head]) if head is not None else sorted(trunk, key=lambda j: sk.depth[j])
    chain = [j for j in chain if parts[j] in ("waist", "chest", "throat", "head")]
    # the joint the arms leave from: the highest trunk joint with an arm (upper arm / clavicle) below it
    arms = {j for j in range(n) if parts[j] in ("clavicle", "upper arm")}
    branch = max((k for k, j in enumerate(chain) if any(int(c) in arms for c in sk.children[j])), default=None)
    if branch is None:
        branch = max(len(chain) - 2, 0)
    pair = find_legs(sk)
    # the mid-hip: a virtual point, the mean of the two thigh joints (added as a blend below)
    hips = [int(leg.upper) for leg in pair] if pair is not None else []
    top = chain[branch] if chain else 0
    body = chain[: branch + 1]
    # the trunk line from the lowest trunk joint up to the arms' joint; the mid-hip is below it
    line = list(body)
    fractions = np.cumsum((0.0,) + TRUNK_LENGTHS) / sum(TRUNK_LENGTHS)  # from the top
    names = ("upper trunk", "middle trunk", "lower trunk")
    if hips:
        mid = rest[hips].mean(axis=0)
        # the line from the top down: top ... lowest trunk joint, then the mid-hip
        down = line[::-1]
        seg = np.linalg.norm(np.diff(rest[down], axis=0), axis=1)
        tail = float(np.linalg.norm(rest[down[-1]] - mid))
        total = seg.sum() + tail
        for k, name in enumerate(names):
            mass, at = DE_LEVA[name]
            s = (fractions[k] + at * (fractions[k + 1] - fractions[k])) * total
            if s <= seg.sum():
                a, b, t = _on_line(down, rest, s / seg.sum() if seg.sum() > 0 else 0.0)
                add(name, mass, a, b, t)
            else:  # on the last piece, lowest trunk joint → mid-hip: split over the two hips
                t = (s - seg.sum()) / tail if tail > 0 else 0.0
                a = down[-1]
                w[a] += mass * (1.0 - t)
                for h in hips:
                    w[h] += mass * t / len(hips)
                listed.append((name, mass, a, -1, t))
    else:
        for k, name in enumerate(names):
            mass, at = DE_LEVA[name]
            a, b, t = _on_line(line[::-1], rest, fractions[k] + at * (fractions[k + 1] - fractions[k]))
            add(name, mass, a, b, t)
    # the head: from its end (the vertex) down to the arms' joint
    head_line = [*chain[branch:]]
    if head_line:
        head_line = head_line + [_end(sk, head_line[-1])]
        mass, at = DE_LEVA["head"]
        a, b, t = _on_line(head_line[::-1], rest, at)
        add("head", mass, a, b, t)
    else:
        w[top] += DE_LEVA["head"][0]
    for j in range(n):
        parent = int(sk.parents[j])
        if parent >= 0 and parts[parent] == parts[j]:
            continue  # a finger or toe joint past the hand or foot along its chain: part of that
        if parts[j] in ("upper arm", "forearm", "hand", "thigh", "shin", "foot"):
            mass, at = DE_LEVA[parts[j]]
            add(parts[j], mass, j, _end(sk, j), at)
    return MassModel(w / w.sum(), tuple(listed))


def points_of(posed: Posed) -> np.ndarray:
    """(F, J + E, 3) the joints then the end-effectors of every frame."""
    return np.concatenate([posed.positions, posed.effectors], axis=-2)


def centre_of_mass(sk: Skeleton, posed: Posed) -> np.ndarray:
    """(F, 3) (or (3,) for one frame) the whole-body centre of mass of posed frames."""
    w = com_weights(sk)
    n = posed.positions.shape[-2]
    return np.einsum("k,...kc->...c", w[:n], posed.positions) + np.einsum("k,...kc->...c", w[n:], posed.effectors)


def film_com(film) -> np.ndarray:
    """(F, 3) the centre of mass of every frame of a film."""
    return centre_of_mass(film.skeleton, forward(film.skeleton, film.roots, film.angles, film.shifts))


# --- support -------------------------------------------------------------------------------------

#: A flat foot stands on its floor strip from this far behind the ankle (a fraction of the
#: ankle-to-toe length: the figure's foot ends at the ankle, a real one has a heel behind it).
HEEL = 0.25


def contact_points(sk: Skeleton, points: np.ndarray, floor: float = FLOOR, on_floor: float = ON_FLOOR) -> np.ndarray:
    """(N, 2) the floor points (x, z) the body stands on in one frame (``points``: (J + E, 3))."""
    n = len(sk)
    out = []
    pair = find_legs(sk)
    shapes = np.asarray(sk.segment_shapes, float)
    radius = 0.5 * shapes.min(axis=1)
    # a joint centre is the end of its parent's segment too: the thicker of the two reaches down
    reach = np.concatenate(
        [
            np.maximum(radius, np.where(sk.parents >= 0, radius[np.maximum(sk.parents, 0)], 0.0)),
            np.zeros(len(points) - n),
        ]
    )
    if pair is not None:
        rest = _rest_points(sk)
        for leg in pair:
            ankle, toe = int(leg.end), n + int(leg.effector)
            if min(points[ankle, UP], points[toe, UP]) - floor > on_floor:
                continue
            flat = points[ankle, UP] - floor <= max(rest[ankle, UP] - rest[toe, UP], 0.0) + on_floor
            a = points[ankle][[0, 2]]
            b = points[toe][[0, 2]]
            d = b - a
            side = np.array([-d[1], d[0]])
            norm = np.linalg.norm(side)
            side = side / norm * 0.5 * shapes[ankle].max() if norm > 1e-9 else np.zeros(2)
            ends = [a - HEEL * d, b] if flat else [b]
            for p in ends:
                out += [p + side, p - side]
    low = points[:, UP] - reach - floor <= on_floor
    out += list(points[low][:, [0, 2]])
    return np.array(out, float).reshape(-1, 2)


def convex_hull(pts: np.ndarray) -> np.ndarray:
    """(H, 2) the convex hull of floor points, counter-clockwise (Andrew's monotone chain)."""
    p = np.unique(np.round(np.asarray(pts, float), 12), axis=0)
    if len(p) <= 2:
        return p
    p = p[np.lexsort((p[:, 1], p[:, 0]))]

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    upper: list = []
    for q in p:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    for q in p[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return np.array(lower[:-1] + upper[:-1])


def signed_distance(point: np.ndarray, hull: np.ndarray) -> float:
    """Distance (cm) of a floor point from a convex polygon: positive outside, negative inside
    (a point or a segment has no inside: the distance to it); NaN for no polygon."""
    q = np.asarray(point, float)
    if len(hull) == 0:
        return float("nan")
    if len(hull) == 1:
        return float(np.linalg.norm(q - hull[0]))
    a = hull
    b = np.roll(hull, -1, axis=0)
    if len(hull) == 2:
        a, b = hull[:1], hull[1:]
    ab = b - a
    t = np.clip(np.sum((q - a) * ab, axis=1) / np.maximum(np.sum(ab * ab, axis=1), 1e-18), 0.0, 1.0)
    edge = float(np.min(np.linalg.norm(q - (a + t[:, None] * ab), axis=1)))
    if len(hull) == 2:
        return edge
    inside = np.all(ab[:, 0] * (q[1] - a[:, 1]) - ab[:, 1] * (q[0] - a[:, 0]) >= 0)
    return -edge if inside else edge


@dataclass
class Balance:
    """Per frame: the centre of mass (F, 3), the support polygons (F lists of (H, 2) x, z) and the
    signed distance (F,) of the centre of mass's floor point from its polygon (> 0 outside)."""

    com: np.ndarray
    polygons: list
    distance: np.ndarray


def balance(sk: Skeleton, posed: Posed, floor: float = FLOOR, on_floor: float = ON_FLOOR) -> Balance:
    """The centre of mass, support polygon and balance of every posed frame."""
    com = centre_of_mass(sk, posed)
    pts = points_of(posed)
    polys, dist = [], np.empty(len(com))
    for f in range(len(com)):
        hull = convex_hull(contact_points(sk, pts[f], floor, on_floor))
        polys.append(hull)
        dist[f] = signed_distance(com[f][[0, 2]], hull)
    return Balance(com, polys, dist)


__all__ = [
    "DE_LEVA",
    "TRUNK_LENGTHS",
    "MassModel",
    "mass_model",
    "com_weights",
    "centre_of_mass",
    "film_com",
    "contact_points",
    "convex_hull",
    "signed_distance",
    "Balance",
    "balance",
]
