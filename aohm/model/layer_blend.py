"""How layers blend over the frames beneath them (the layers are ``aohm.model.layers``).

- additive: each joint it moves turns by its offset in the joint's own frame, scaled by the
  weight along the offset's axis, R = R_base · exp(w · log ΔR) (so weights a and b of one offset
  make a + b); a joint without all three freedoms (a flexion joint) adds w times its offset to
  its states; the root's translation gains w · Δroot;
- override: each joint it holds turns from the base towards the layer's state by the weight,
  R = R_base · (R_baseᵀ R_layer)^w (at weight 1 exactly the layer's state); the root moves the
  weight of the way to the layer's position.

A frame and joint no playing layer touches keeps the base to the bit, so weight 0, a mute or
removing a layer gives back exactly the frames beneath. The live inbetweener's part (settling
the keys beneath the layers) is ``aohm.interp.layers``.
"""

from __future__ import annotations

import numpy as np

from aohm.model.layers import Layer, LayerError, playing, span_union
from aohm.model.pose import into_limits, limit_mask, wrapped_dofs
from aohm.model.rotation import joint_rotation, joint_states, wrap_degrees


# --- rotations as vectors ---------------------------------------------------------------------
def rotation_vectors(m: np.ndarray) -> np.ndarray:
    """Rotation vectors (..., 3) radians (axis × angle, angle in [0, π]) of matrices (..., 3, 3),
    through the quaternion picked by its largest component (Shepperd: no cancellation)."""
    m = np.asarray(m, float)
    m00, m11, m22 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    tr = m00 + m11 + m22
    pick = np.argmax(np.stack([tr, m00, m11, m22], -1), -1)
    q = np.empty(m.shape[:-2] + (4,))
    d21, d02, d10 = m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]
    s01, s02, s12 = m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        for case, big, rest in (
            (0, 1 + tr, (d21, d02, d10)),
            (1, 1 + m00 - m11 - m22, (d21, s01, s02)),
            (2, 1 - m00 + m11 - m22, (d02, s01, s12)),
            (3, 1 - m00 - m11 + m22, (d10, s02, s12)),
        ):
            at = pick == case
            if not at.any():
                continue
            r = np.sqrt(np.maximum(big[at], 0.0)) * 0.5
            others = [x[at] / (4 * r) for x in rest]
            order = {
                0: (r, *others),
                1: (others[0], r, others[1], others[2]),
                2: (others[0], others[1], r, others[2]),
                3: (others[0], others[1], others[2], r),
            }[case]
            q[at] = np.stack(order, -1)
    q = np.where(q[..., :1] < 0, -q, q)  # w ≥ 0: the short way
    s = np.linalg.norm(q[..., 1:], axis=-1)
    angle = 2.0 * np.arctan2(s, q[..., 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.where(s > 0, angle / np.where(s > 0, s, 1.0), 2.0)  # small angles: 2·(x, y, z)
    return q[..., 1:] * scale[..., None]


def vector_rotations(v: np.ndarray) -> np.ndarray:
    """Matrices (..., 3, 3) of rotation vectors (..., 3) radians (Rodrigues)."""
    v = np.asarray(v, float)
    a = np.linalg.norm(v, axis=-1)
    safe = np.where(a > 0, a, 1.0)
    k = v / safe[..., None]
    x, y, z = k[..., 0], k[..., 1], k[..., 2]
    K = np.zeros(v.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 0] = -z, y, z
    K[..., 1, 2], K[..., 2, 0], K[..., 2, 1] = -x, -y, x
    s, c = np.sin(a)[..., None, None], (1 - np.cos(a))[..., None, None]
    return np.eye(3) + s * K + c * (K @ K)


def turning(skeleton) -> np.ndarray:
    """(J,) bool: joints free in all three degrees of freedom (spherical + twist), whose offsets
    are rotations in the joint's own frame. A joint with fewer (a flexion joint: the elbow, the
    knee) cannot take every rotation, and the product of two of its rotations would leave its
    degrees of freedom; its offsets are offsets of its states (θ, ψ), which turn it about its
    own axes, so they compose too (u + v = u · v)."""
    return skeleton.free.all(axis=1) & ~skeleton.flexion


def _short(d: np.ndarray, wrapped: np.ndarray) -> np.ndarray:
    return np.where(wrapped, wrap_degrees(d), d)


def edit_offsets(skeleton, before, after) -> np.ndarray:
    """(J, 3) offsets that turn the states ``before`` (J, 3) into ``after``: for a joint free in
    all three degrees of freedom the rotation vector (degrees) of ΔR = R_beforeᵀ · R_after in its
    own frame; for any other joint the change of its states, the short way round; zero where a
    joint did not change."""
    out = np.zeros((len(skeleton), 3))
    full, wrapped = turning(skeleton), wrapped_dofs(skeleton)
    for j in np.flatnonzero((np.asarray(before) != np.asarray(after)).any(axis=1)).tolist():
        if full[j]:
            d = joint_rotation(skeleton, j, before[j]).T @ joint_rotation(skeleton, j, after[j])
            out[j] = np.degrees(rotation_vectors(d))
        else:
            out[j] = _short(np.asarray(after[j], float) - np.asarray(before[j], float), wrapped[j])
            out[j, ~skeleton.free[j]] = 0.0
    return out


def _states(skeleton, j: int, local: np.ndarray, near: np.ndarray, wrapped: np.ndarray) -> np.ndarray:
    """States of joint j for local rotations (R, 3, 3), each periodic degree of freedom taken
    the turn nearest ``near`` (the base's state: no jump of 360° between frames), the degrees of
    freedom the joint lacks at their rest value."""
    s = joint_states(skeleton, j, local)
    w = wrapped[j]
    s[:, w] = near[:, w] + wrap_degrees(s[:, w] - near[:, w])
    fixed = ~skeleton.free[j]
    s[:, fixed] = skeleton.rest_state[j, fixed]
    return s


# --- composing ------------------------------------------------------------------------------
def compose(film, rows: np.ndarray, roots: np.ndarray, angles: np.ndarray, layers=None, limits: bool = True):
    """The layered (roots, angles) of 0-based frames ``rows`` from their base (roots (R, 3),
    angles (R, J, 3); not changed). Frames and joints no playing layer touches keep the base
    to the bit. ``limits`` False: the layers' offsets as they are, a joint pushed past its limits
    left there (what ``aohm.interp.layers.past_limits`` reads to say where a layer was stopped)."""
    sk = film.skeleton
    base_angles = angles
    roots, angles = roots.copy(), angles.copy()
    wrapped, full = wrapped_dofs(sk), turning(sk)
    touched: set[int] = set()
    for lay in playing(film.layers if layers is None else layers):
        w = lay.envelope(rows)
        sel = np.flatnonzero(w > 0)
        if not len(sel):
            continue
        w = w[sel]
        vals, lroots = lay.values_at(rows[sel])
        touched.update(int(j) for j in np.flatnonzero(lay.joints))
        if lay.blend == "additive":
            if lay.root:
                moving = (lroots != 0).any(axis=1)
                roots[sel[moving]] += w[moving, None] * lroots[moving]
            for j in np.flatnonzero(lay.joints).tolist():
                moving = (vals[:, j] != 0).any(axis=1)
                if not moving.any():
                    continue
                at = sel[moving]
                base = angles[at, j]
                if not full[j]:
                    angles[at, j] = base + w[moving, None] * vals[moving, j]
                    continue
                d = vector_rotations(np.radians(vals[moving, j]) * w[moving, None])
                angles[at, j] = _states(sk, j, joint_rotation(sk, j, base) @ d, base, wrapped)
        else:
            whole = w == 1.0
            if lay.root:
                roots[sel] = np.where(whole[:, None], lroots, roots[sel] + w[:, None] * (lroots - roots[sel]))
            for j in np.flatnonzero(lay.joints).tolist():
                angles[sel[whole], j] = vals[whole, j]
                part = ~whole
                if not part.any():
                    continue
                at = sel[part]
                base = angles[at, j]
                if not full[j]:
                    angles[at, j] = base + w[part, None] * _short(vals[part, j] - base, wrapped[j])
                    continue
                rb = joint_rotation(sk, j, base)
                rel = np.swapaxes(rb, -1, -2) @ joint_rotation(sk, j, vals[part, j])
                d = vector_rotations(rotation_vectors(rel) * w[part, None])
                angles[at, j] = _states(sk, j, rb @ d, base, wrapped)
    if touched and limits:
        # a joint never leaves its limits (thesis section 2.3): an offset spread onto frames
        # whose base is nearer a limit than the edited frame's (a mirror edit spread over a
        # walk put RELBOW θ at -40°, its range 0-145°) stops at the limit, the base its anchor;
        # every touched joint of the frames the layers changed in one pass of the limit table
        js = np.array(sorted(touched))
        changed = (angles[:, js] != base_angles[:, js]).any(axis=2)  # (R, M); the rest: the base, to the bit
        moved = np.flatnonzero(changed.any(axis=1))
        if len(moved):
            bad = ~limit_mask(sk, angles[moved], js) & changed[moved]
            for c in np.flatnonzero(bad.any(axis=0)):
                j, out = int(js[c]), moved[bad[:, c]]
                angles[out, j] = into_limits(sk, j, angles[out, j], base_angles[out, j])
    return roots, angles


def uncompose(film, rows: np.ndarray, roots: np.ndarray, angles: np.ndarray, base_angles: np.ndarray):
    """The base (roots, angles) beneath layered frames ``rows`` (each playing layer undone,
    the last first), and (R, J) which joints could not be found (held by a full-weight override:
    there the base keeps ``base_angles``). Below full weight an override can show only states
    within (1 − w)·180° of its own (a slerp from any base): a state further away gets the base
    on the far side, so the frame shows the nearest state the override allows."""
    sk = film.skeleton
    roots, angles = roots.copy(), angles.copy()
    wrapped, full = wrapped_dofs(sk), turning(sk)
    lost = np.zeros(angles.shape[:2], bool)
    lost_root = np.zeros(len(rows), bool)
    for lay in reversed(playing(film.layers)):
        w = lay.envelope(rows)
        sel = np.flatnonzero(w > 0)
        if not len(sel):
            continue
        w = w[sel]
        vals, lroots = lay.values_at(rows[sel])
        if lay.blend == "additive":
            if lay.root:
                roots[sel] -= w[:, None] * lroots
            for j in np.flatnonzero(lay.joints).tolist():
                moving = (vals[:, j] != 0).any(axis=1)
                at = sel[moving]
                if not len(at):
                    continue
                if not full[j]:
                    angles[at, j] = angles[at, j] - w[moving, None] * vals[moving, j]
                    continue
                d = vector_rotations(-np.radians(vals[moving, j]) * w[moving, None])
                angles[at, j] = _states(sk, j, joint_rotation(sk, j, angles[at, j]) @ d, angles[at, j], wrapped)
        else:
            whole = w == 1.0
            if lay.root:
                lost_root[sel[whole]] = True
                p = ~whole
                roots[sel[p]] = (roots[sel[p]] - w[p, None] * lroots[p]) / (1.0 - w[p, None])
            for j in np.flatnonzero(lay.joints).tolist():
                lost[sel[whole], j] = True
                p = ~whole
                if not p.any():
                    continue
                at = sel[p]
                if not full[j]:  # s = b + w·(L − b) → b = (s − w·L) / (1 − w), L taken the turn nearest s
                    s_ = angles[at, j]
                    lv = s_ + _short(vals[p, j] - s_, wrapped[j])
                    angles[at, j] = (s_ - w[p, None] * lv) / (1.0 - w[p, None])
                    continue
                rl = joint_rotation(sk, j, vals[p, j])
                rel = np.swapaxes(rl, -1, -2) @ joint_rotation(sk, j, angles[at, j])
                d = vector_rotations(rotation_vectors(rel) / (1.0 - w[p, None]))
                angles[at, j] = _states(sk, j, rl @ d, base_angles[at, j], wrapped)
    return roots, angles, lost, lost_root


def recompose(film, rows: np.ndarray) -> None:
    """The film's frames ``rows`` become their base with the layers over it, in place."""
    rows = np.asarray(rows, int)
    if not len(rows):
        return
    film.roots[rows], film.angles[rows] = compose(film, rows, film.base_roots[rows], film.base_angles[rows])


# --- layers put on, changed, taken off -----------------------------------------------------------
def set_layers(film, layers) -> tuple[int, int] | None:
    """The film's layers become ``layers`` (a tuple, or None / empty for none), in place; the
    frames either set of layers covers are composed again. The film must be settled. Returns
    the 0-based frames (start, stop) that may have changed."""
    old = film.layers or ()
    new = tuple(layers or ())
    n = len(film)
    if not old and not new:
        return None
    if not old:
        film.base_roots, film.base_angles = film.roots.copy(), film.angles.copy()
    reach = np.flatnonzero(span_union(old, n) | span_union(new, n))
    film.layers = new or None
    if not new:
        film.roots, film.angles = film.base_roots, film.base_angles
        del film.base_roots, film.base_angles
        return (int(reach[0]), int(reach[-1]) + 1) if len(reach) else None
    if not len(reach):
        return None
    a, b = int(reach[0]), int(reach[-1]) + 1
    film.roots[a:b], film.angles[a:b] = film.base_roots[a:b], film.base_angles[a:b]
    recompose(film, np.arange(a, b))
    return a, b


def flatten(film) -> None:
    """The layers become part of the frames (``aohm bake``): the film keeps the frames it
    shows and no layers, in place."""
    if film.layers:
        film.layers = None
        del film.base_roots, film.base_angles


def layer_of_edit(
    film,
    name: str,
    before,
    after,
    frame: int,
    first: int,
    last: int,
    falloff: int,
    weight: float = 1.0,
    blend: str = "additive",
) -> Layer:
    """A layer of one pose edit (``before`` → ``after`` at 1-based ``frame``) over frames
    first..last: additive, its offsets in each joint's own frame; override, the edited pose."""
    sk = film.skeleton
    b_a, a_a = np.asarray(before.angles, float), np.asarray(after.angles, float)
    joints = (b_a != a_a).any(axis=1)
    droot = np.asarray(after.root, float) - np.asarray(before.root, float)
    if blend == "additive":
        values, roots = edit_offsets(sk, b_a, a_a), droot
    else:
        values, roots = a_a.copy(), np.asarray(after.root, float).copy()
    values[~joints] = 0.0  # only the joints it moves are the layer's (and its file's)
    if not (droot != 0).any():
        roots = np.zeros(3)
    return Layer(
        name,
        int(first),
        int(last),
        int(falloff),
        float(weight),
        blend,
        key_frames=np.array([frame - 1]),
        values=values[None],
        roots=roots[None],
        joints=joints,
        root=bool((droot != 0).any()),
    )


def keyed_layer(film, layer: Layer, frame: int, before, after) -> Layer:
    """``layer`` with a key at 1-based ``frame`` that turns the pose shown there from ``before``
    into ``after`` (a pose edit while the layer is active): the key holds the layer's present
    values with the edit's change on top, divided by the layer's weight at that frame, so the
    frame shows ``after`` when the layer is the last to act (a later layer composes over it).
    Joints and the root the edit moves join what the layer moves."""
    sk = film.skeleton
    i = frame - 1
    w = float(layer.envelope(np.array([i]))[0])
    if not w > 0:
        raise LayerError(
            f"layer {layer.name} does not reach frame {frame} (its weight there is 0): "
            "edit within its range or make the base active"
        )
    b_a, a_a = np.asarray(before.angles, float), np.asarray(after.angles, float)
    changed = (b_a != a_a).any(axis=1)
    droot = np.asarray(after.root, float) - np.asarray(before.root, float)
    vals, roots = (x[0].copy() for x in layer.values_at(np.array([i])))
    full, wrapped = turning(sk), wrapped_dofs(sk)
    additive = layer.blend == "additive"
    base_a = None if additive else film.base_angles[i]
    for j in np.flatnonzero(changed).tolist():
        if additive:
            if full[j]:
                d = joint_rotation(sk, j, b_a[j]).T @ joint_rotation(sk, j, a_a[j])
                cur = vector_rotations(np.radians(vals[j]) * w)
                vals[j] = np.degrees(rotation_vectors(cur @ d)) / w
            else:
                vals[j] = vals[j] + _short(a_a[j] - b_a[j], wrapped[j]) / w
        else:  # the state that, at weight w from the base, shows after
            if w == 1.0:
                vals[j] = a_a[j]
            elif full[j]:
                assert base_a is not None  # an override layer has its base
                rb = joint_rotation(sk, j, base_a[j])
                rel = rb.T @ joint_rotation(sk, j, a_a[j])
                vals[j] = joint_states(sk, j, rb @ vector_rotations(rotation_vectors(rel) / w))
            else:
                assert base_a is not None
                vals[j] = base_a[j] + _short(a_a[j] - base_a[j], wrapped[j]) / w
    moved_root = bool((droot != 0).any())
    if moved_root:
        if additive:
            roots = roots + droot / w
        else:
            b = film.base_roots[i]
            roots = np.asarray(after.root, float) if w == 1.0 else b + (np.asarray(after.root, float) - b) / w
    joints = layer.joints | changed
    kf = layer.key_frames
    at = int(np.searchsorted(kf, i))
    values, key_roots = layer.values.copy(), layer.roots.copy()
    new_joints = joints & ~layer.joints
    if not additive and new_joints.any():  # a joint the override did not hold: its other keys hold the base
        values[:, new_joints] = film.base_angles[kf][:, new_joints]
    if not additive and moved_root and not layer.root:
        key_roots[:] = film.base_roots[kf]
    if at < len(kf) and kf[at] == i:
        values[at], key_roots[at] = vals, roots
    else:
        kf = np.insert(kf, at, i)
        values = np.insert(values, at, vals, axis=0)
        key_roots = np.insert(key_roots, at, roots, axis=0)
    return layer.with_(key_frames=kf, values=values, roots=key_roots, joints=joints, root=layer.root or moved_root)


def recompose_spans(film):
    """The film with every frame composed again from the base (frames joined from other films,
    or moved: under the layers they show what the layers give, elsewhere their base); returns it."""
    film.roots, film.angles = compose(film, np.arange(len(film)), film.base_roots, film.base_angles)
    return film
