"""Joint angles in anatomical terms (docs/design.md section 3, "Anatomical values").

The files and the thesis keep each joint's (θ, φ, ψ) in its limit frame; animators,
ergonomists and biomechanists read flexion, abduction and rotation, zero at rest. This module
converts one into the other, exactly both ways.

The convention is the ISB's (Wu et al. 2002, lower limb and spine; Wu et al. 2005, upper
limb) adapted to this figure. In the initial orientation every body frame is the world's
(+X the figure's left, +Y up, +Z forward), so a joint's rotation R relative to its parent
(model.rotation: the identity at rest) is read in those axes:

* ``cardan`` (hips, trunk, the body's own orientation, and the hinges: knees, elbows, neck):
  the ISB joint coordinate system R = Rot(e1, flexion) · Rot(e2, abduction) · Rot(e3,
  rotation) — flexion about the mediolateral axis, then about the floating anteroposterior
  axis, then about the long axis of the distal segment. A hinge has no second angle: it reads
  0 there and the joint does not offer it.
* ``swing`` (shoulders): ISB's Y-X-Y sequence for the shoulder has its first and third axes
  on one line when the arm hangs at the side — at rest — and every Cardan order locks inside
  the shoulder's reach (arms out in a T, or straight ahead). So the shoulder reads the swing
  of the upper arm from its rest direction as a rotation vector, whose components about the
  flexion and the abduction axes are flexion and abduction, then the twist about the arm's
  long axis is its rotation (R = Swing · Rot(e3, rotation)); it locks only with the arm
  straight overhead, beyond the figure's limits.
* ``direction`` (ankles, wrists, throat, clavicles): joints without twist (thesis: spherical
  motion only) have two degrees of freedom, the direction of their segment; they read the
  two ISB angles that turn the segment's rest direction r0 there, d = Rot(e1, a1) · Rot(e2,
  a2) · r0 (the twist of the segment follows from its swing and is not theirs to set).

Each axis vector carries its sign, so a positive value is always the named movement: flexion
(dorsiflexion at the ankle, forward bending of trunk and head), abduction (radial deviation at
the wrist), internal rotation (pronation at the elbow) — on the left and the right alike; for
the trunk and the neck lateral bending to the right and axial rotation to the left, as ISB's
right-handed axes give. Which joint is which follows its name (the default figure's 18
joints); a joint of another figure (a capture's) has no anatomical reading and keeps θ φ ψ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.model.rotation import axis_angle, direction, joint_rotation, joint_states, polar_angles, wrap_degrees
from aohm.model.skeleton import Skeleton

X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def _neg(v):
    return tuple(-c for c in v)


@dataclass(frozen=True)
class Axis:
    """One anatomical axis: the word files and commands use, the panel's label, and the signed
    unit vector (world axes at rest) a positive value turns about."""

    word: str
    label: str
    vector: tuple[float, float, float]


@dataclass(frozen=True)
class Convention:
    """How one joint reads: ``kind`` cardan | swing | direction, its ``axes`` in order (three
    for cardan and swing, two for direction) and which of them the joint has (``present``)."""

    kind: str
    axes: tuple[Axis, ...]
    present: tuple[int, ...]

    @property
    def words(self) -> tuple[str, ...]:
        return tuple(self.axes[k].word for k in self.present)

    @property
    def shown(self) -> tuple[Axis, ...]:
        return tuple(self.axes[k] for k in self.present)


def _limb(side: int, flexion, rotation_word="rotation", rotation_label="internal + / external − rotation"):
    """Hip, shoulder, knee, elbow: flexion about ±X, abduction about ±Z (outwards is +X on the
    left), internal rotation about ∓Y (the front turns towards the midline)."""
    return (
        Axis("flexion", "flexion + / extension −", flexion),
        Axis("abduction", "abduction + / adduction −", Z if side > 0 else _neg(Z)),
        Axis(rotation_word, rotation_label, _neg(Y) if side > 0 else Y),
    )


def _spine():
    return (
        Axis("flexion", "flexion (forward) + / extension −", X),
        Axis("bending", "lateral bending, right + / left −", Z),
        Axis("rotation", "axial rotation, left + / right −", Y),
    )


def _conventions() -> dict[str, Convention]:
    out = {
        "WAIST": Convention("cardan", _spine(), (0, 1, 2)),
        "UPPERTORSO": Convention("cardan", _spine(), (0, 1, 2)),
        "THROAT": Convention("direction", _spine()[:2], (0, 1)),
        "NECK": Convention("cardan", _spine(), (0, 2)),
    }
    for side, p in ((1, "L"), (-1, "R")):
        out[p + "HIP"] = Convention("cardan", _limb(side, _neg(X)), (0, 1, 2))
        out[p + "KNEE"] = Convention("cardan", _limb(side, X), (0, 2))
        out[p + "SHOULDER"] = Convention("swing", _limb(side, _neg(X)), (0, 1, 2))
        out[p + "ELBOW"] = Convention("cardan", _limb(side, _neg(X), "rotation", "pronation + / supination −"), (0, 2))
        out[p + "ANKLE"] = Convention(
            "direction",
            (
                Axis("flexion", "dorsiflexion + / plantarflexion −", _neg(X)),
                Axis("rotation", "internal + / external − rotation (toe in +)", _neg(Y) if side > 0 else Y),
            ),
            (0, 1),
        )
        # the figure's palms face the thighs (thumbs forward): the wrist flexes about Z
        out[p + "WRIST"] = Convention(
            "direction",
            (
                Axis("flexion", "flexion (palm) + / extension −", _neg(Z) if side > 0 else Z),
                Axis("deviation", "radial deviation + / ulnar −", _neg(X)),
            ),
            (0, 1),
        )
        out[p + "CLAVICLE"] = Convention(
            "direction",
            (
                Axis("protraction", "protraction (forward) + / retraction −", _neg(Y) if side > 0 else Y),
                Axis("elevation", "elevation + / depression −", Z if side > 0 else _neg(Z)),
            ),
            (0, 1),
        )
    return out


#: the anatomical reading of each joint of the default figure, by name
CONVENTIONS: dict[str, Convention] = _conventions()
#: every word a file or a command may use for an anatomical axis
AXIS_WORDS: tuple[str, ...] = ("flexion", "abduction", "bending", "deviation", "protraction", "elevation", "rotation")
#: which degrees of freedom (θ, φ, ψ) each kind needs (a joint of another kind is not read)
_NEEDS = {
    "cardan": ((True, True, True), (True, False, True)),
    "swing": ((True, True, True),),
    "direction": ((True, True, False),),
}


def axis_words(joint_name: str) -> tuple[str, ...] | None:
    """The anatomical axes a joint of this name has (None: it has no anatomical reading)."""
    c = CONVENTIONS.get(joint_name)
    return None if c is None else c.words


def convention(skeleton: Skeleton, joint: int) -> Convention | None:
    """How ``joint`` of ``skeleton`` reads, or None: a joint the table does not name, or whose
    degrees of freedom are not those of its kind (a figure file that changed them)."""
    c = CONVENTIONS.get(skeleton.names[joint])
    if c is None:
        return None
    free = tuple(bool(f) for f in skeleton.free[joint])
    if free not in _NEEDS[c.kind] or (c.kind == "cardan" and len(c.present) == 2) != (free == (True, False, True)):
        return None
    return c


def _vectors(c: Convention) -> np.ndarray:
    return np.array([a.vector for a in c.axes], float)


def _rot(axis, angle_deg) -> np.ndarray:
    """Rotations (..., 3, 3) by ``angle_deg`` about a signed world axis (±X, ±Y or ±Z): the
    elementary rotation written out (the panel converts hundreds of values per edit)."""
    a = np.radians(np.asarray(angle_deg, float))
    axis = np.asarray(axis, float)
    i = int(np.argmax(np.abs(axis)))
    if abs(axis[i]) != 1.0 or np.count_nonzero(axis) != 1:
        return axis_angle(np.broadcast_to(axis, a.shape + (3,)), a)
    c, s = np.cos(a), np.sin(a) * axis[i]
    j, k = (i + 1) % 3, (i + 2) % 3
    m = np.zeros(a.shape + (3, 3))
    m[..., i, i] = 1.0
    m[..., j, j], m[..., j, k] = c, -s
    m[..., k, j], m[..., k, k] = s, c
    return m


# --- the three kinds, each way -------------------------------------------------------------------
def _cardan_angles(e: np.ndarray, r: np.ndarray) -> np.ndarray:
    """(α, β, γ) degrees with R = Rot(e1, α) · Rot(e2, β) · Rot(e3, γ), e orthonormal: in the
    right-handed basis P = (e1, e2, e1 × e2) the product is Rx(α)·Ry(β)·Rz(±γ)."""
    e3 = np.cross(e[0], e[1])
    hand = float(np.dot(e3, e[2]))  # +1 or -1: e3 = hand · (e1 × e2)
    p = np.stack([e[0], e[1], e3], axis=1)
    m = p.T @ r @ p
    beta = np.arctan2(m[..., 0, 2], np.hypot(m[..., 0, 0], m[..., 0, 1]))
    alpha = np.arctan2(-m[..., 1, 2], m[..., 2, 2])
    gamma = np.arctan2(-m[..., 0, 1], m[..., 0, 0]) * hand
    return np.degrees(np.stack([alpha, beta, gamma], axis=-1))


def _cardan_matrix(e: np.ndarray, v: np.ndarray) -> np.ndarray:
    return _rot(e[0], v[..., 0]) @ _rot(e[1], v[..., 1]) @ _rot(e[2], v[..., 2])


def _swing_angles(e: np.ndarray, r: np.ndarray) -> np.ndarray:
    """(flexion, abduction, rotation): the swing taking the long axis l = ±e3 to R·l as a
    rotation vector w (its components along e1 and e2), then the twist Swingᵀ·R about e3."""
    l = e[2]
    lr = r @ l
    cross = np.cross(l, lr)
    s = np.linalg.norm(cross, axis=-1)
    angle = np.arctan2(s, lr @ l)
    unit = cross / np.where(s > 1e-300, s, 1.0)[..., None]
    w = unit * angle[..., None]
    swing = axis_angle(np.where((s > 1e-300)[..., None], unit, e[0]), angle)
    twist = np.swapaxes(swing, -1, -2) @ r
    # the twist is about l: read it as the angle that turns e1 to twist · e1, about l
    t1 = twist @ e[0]
    gamma = np.arctan2(np.cross(e[0], t1) @ l, t1 @ e[0])
    return np.stack([np.degrees(w @ e[0]), np.degrees(w @ e[1]), np.degrees(gamma)], axis=-1)


def _swing_matrix(e: np.ndarray, v: np.ndarray) -> np.ndarray:
    w = np.radians(v[..., 0])[..., None] * e[0] + np.radians(v[..., 1])[..., None] * e[1]
    angle = np.linalg.norm(w, axis=-1)
    unit = np.where((angle > 1e-300)[..., None], w / np.where(angle > 1e-300, angle, 1.0)[..., None], e[0])
    return axis_angle(unit, angle) @ _rot(e[2], v[..., 2])


def _direction_angles(e: np.ndarray, r0: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(a1, a2) degrees with Rot(e1, a1) · Rot(e2, a2) · r0 = d, e1 ⊥ e2 (a2 the one nearer 0).

    Rot(e1, ·) keeps the e1 component, so d·e1 = p cos a2 + q sin a2 with p = r0·e1 and
    q = r0·(e1 × e2); a1 then turns Rot(e2, a2)·r0 to d about e1."""
    p, q = float(r0 @ e[0]), float(r0 @ np.cross(e[0], e[1]))
    amp = np.hypot(p, q)
    c = np.clip((d @ e[0]) / amp, -1.0, 1.0)
    base = np.arctan2(q, p)
    # the solution of cos(a2 − base) = c nearer 0: base ± acos(c)
    cands = np.stack([base + np.arccos(c), base - np.arccos(c)], axis=-1)
    cands = np.arctan2(np.sin(cands), np.cos(cands))
    a2 = np.take_along_axis(cands, np.argmin(np.abs(cands), axis=-1)[..., None], axis=-1)[..., 0]
    u = (axis_angle(np.broadcast_to(e[1], a2.shape + (3,)), a2) @ r0[:, None])[..., 0]
    # the angle about e1 from u to d, both taken perpendicular to e1
    u_p = u - (u @ e[0])[..., None] * e[0]
    d_p = d - (d @ e[0])[..., None] * e[0]
    a1 = np.arctan2(np.cross(u_p, d_p) @ e[0], np.sum(u_p * d_p, axis=-1))
    return np.degrees(np.stack([a1, a2], axis=-1))


def _direction_vector(e: np.ndarray, r0: np.ndarray, v: np.ndarray) -> np.ndarray:
    return (_rot(e[0], v[..., 0]) @ _rot(e[1], v[..., 1]) @ r0[:, None])[..., 0]


def rest_direction(skeleton: Skeleton, joint: int) -> np.ndarray:
    """The unit direction of the joint's segment at rest (world axes)."""
    v = skeleton.segment_vectors[joint]
    return v / np.linalg.norm(v)


# --- the public conversion -------------------------------------------------------------------------
def anatomical(skeleton: Skeleton, joint: int, states) -> np.ndarray:
    """The anatomical values (degrees, ``convention(...).words`` order) of ``joint``'s states
    (θ, φ, ψ) degrees (..., 3) → (..., n); ValueError for a joint without a reading."""
    c = reading(skeleton, joint)
    e = _vectors(c)
    states = np.asarray(states, float)
    if c.kind == "direction":
        a = np.radians(states)
        d = direction(a[..., 0], a[..., 1]) @ skeleton.limit_frames[joint].T  # L · dir(θ, φ)
        out = _direction_angles(e, rest_direction(skeleton, joint), d)
    else:
        r = joint_rotation(skeleton, joint, states)
        out = (_cardan_angles(e, r) if c.kind == "cardan" else _swing_angles(e, r))[..., list(c.present)]
    # the rest state reads zero to the last bit (not the rounding of its matrices)
    at_rest = np.all(states == skeleton.rest_state[joint], axis=-1)
    return np.where(at_rest[..., None], 0.0, out)


def states_from_anatomical(skeleton: Skeleton, joint: int, values) -> np.ndarray:
    """The inverse of :func:`anatomical`: (θ, φ, ψ) degrees (..., 3) of anatomical values (..., n)."""
    c = reading(skeleton, joint)
    e = _vectors(c)
    v = np.asarray(values, float)
    if c.kind == "direction":
        d = _direction_vector(e, rest_direction(skeleton, joint), v)
        t, p = polar_angles(d @ skeleton.limit_frames[joint])  # Lᵀ · d
        out = np.zeros(v.shape[:-1] + (3,))
        out[..., 0], out[..., 1] = np.degrees(t), np.degrees(p)
        return _rest_where_zero(skeleton, joint, v, out)
    full = np.zeros(v.shape[:-1] + (3,))
    full[..., list(c.present)] = v
    r = _cardan_matrix(e, full) if c.kind == "cardan" else _swing_matrix(e, full)
    return _rest_where_zero(skeleton, joint, v, joint_states(skeleton, joint, r))


def _rest_where_zero(skeleton: Skeleton, joint: int, values, states) -> np.ndarray:
    """Zero on every axis is the rest state itself, to the last bit (STAND returns exactly)."""
    at_rest = np.all(np.asarray(values) == 0.0, axis=-1)
    return np.where(at_rest[..., None], skeleton.rest_state[joint], states)


def set_axis(skeleton: Skeleton, joint: int, state, word: str, value: float, relative: bool = False) -> np.ndarray:
    """The state (θ, φ, ψ) with one anatomical axis set to ``value`` (or moved by it), the
    other axes held: what `rotate LHIP flexion to 30` and the panel's sliders do."""
    c = reading(skeleton, joint)
    if word not in c.words:
        raise ValueError(f"{skeleton.names[joint]} has no {word}: its anatomical axes are {', '.join(c.words)}")
    values = anatomical(skeleton, joint, state)
    k = c.words.index(word)
    values[k] = values[k] + value if relative else value
    return states_from_anatomical(skeleton, joint, values)


def pose_anatomical(skeleton: Skeleton, angles) -> dict[str, dict[str, float]]:
    """{joint: {word: degrees}} of a pose's angles (J, 3), for the joints with a reading."""
    out = {}
    for j, name in enumerate(skeleton.names):
        c = convention(skeleton, j)
        if c is not None:
            v = wrap_degrees(anatomical(skeleton, j, angles[j]))
            out[name] = {w: float(x) for w, x in zip(c.words, v)}
    return out


def reading(skeleton: Skeleton, joint: int) -> Convention:
    """The joint's convention; ValueError for a joint with no anatomical reading."""
    c = convention(skeleton, joint)
    if c is None:
        raise ValueError(f"{skeleton.names[joint]} has no anatomical reading (only θ, φ, ψ)")
    return c
