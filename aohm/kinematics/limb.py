"""A two-segment limb of a figure (upper joint U: shoulder, hip; middle joint M: elbow, knee;
end joint E: wrist, ankle) and what the reach solver precomputes about it (thesis section
3.2.1; docs/design.md section 3 "Reach").

``limb_of`` finds the limb ending at a joint, once per skeleton; ``hang_frame`` composes the
chain above U (the frame the limb hangs from) on floats for one pose or arrays for many
(``components``), and ``parent_frames`` is it for poses given as arrays.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

import numpy as np

from aohm.errors import AohmError
from aohm.kinematics import sphere
from aohm.kinematics.components import ARRAYS, FLOATS, mat_mul, mat_vec, rows_of, swing_rows
from aohm.kinematics.triangle import span
from aohm.model.limits import RangeLimit
from aohm.model.rotation import direction, swing_twist
from aohm.model.skeleton import Skeleton

#: Reach distances are compared with this slack (cm) so goals made by forward kinematics at
#: full stretch still count as reachable.
REACH_SLACK = 1e-9


@dataclass(frozen=True, eq=False)
class Limb:
    """A two-segment limb of a figure, with what the solver precomputes about it."""

    upper: int
    middle: int
    end: int
    upper_length: float
    lower_length: float
    ancestors: tuple[int, ...]  # root .. parent of the upper joint
    bend_azimuth: float  # azimuth of M's bend plane in U's twist-free body frame (rad)
    reference: tuple[float, float, float]  # swivel α = 0 direction, in U's limit frame
    fallback: tuple[float, float, float]  # used where ŵ is parallel to ``reference``
    polygon: sphere.PolygonTest | None
    theta_range: tuple[float, float] | None  # U, radians
    phi_range: RangeLimit | None  # U's RangeLimit (degrees) or None
    psi_range: tuple[float, float]  # U, radians (±π when unlimited)
    flexion_range: tuple[float, float] | None  # M's θ, degrees
    names: tuple[str, str, str] = ("", "", "")
    bend: tuple[float, float] = (1.0, 0.0)  # cos, sin of ``bend_azimuth``
    flexion_limits: tuple[float, float] | None = None  # M's θ, radians
    # a limb without a spherical polygon has no edges: (0, 3) each
    edge_normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)), repr=False)
    edge_start: np.ndarray = field(
        default_factory=lambda: np.zeros((0, 3)), repr=False
    )  # n × a: p · (n × a) ≥ 0 past a
    edge_end: np.ndarray = field(
        default_factory=lambda: np.zeros((0, 3)), repr=False
    )  # b × n: p · (b × n) ≥ 0 before b

    @property
    def reach(self) -> float:
        return self.upper_length + self.lower_length


_LIMBS: "weakref.WeakKeyDictionary[Skeleton, dict]" = weakref.WeakKeyDictionary()


def _along_pole(vec) -> float | None:
    """Length of ``vec`` if it points along +z (a segment along its joint's pole), else None."""
    n = float(np.linalg.norm(vec))
    if n < 1e-9 or np.hypot(vec[0], vec[1]) > 1e-9 * max(n, 1.0) or vec[2] <= 0:
        return None
    return n


def limb_of(skeleton: Skeleton, joint: str) -> Limb | None:
    """The two-segment limb ending at the joint named ``joint`` (its parent and grandparent), or None when the
    joint does not end one: the grandparent must be spherical + twist, the parent a flexion
    joint bending about the upper segment, and each segment must run to the next joint."""
    cache = _LIMBS.setdefault(skeleton, {})
    if joint in cache:
        return cache[joint]
    e = skeleton.joint_index(joint)
    cache[joint] = limb = _build_limb(skeleton, e)
    return limb


def _build_limb(sk: Skeleton, e: int) -> Limb | None:
    m = int(sk.parents[e])
    if m < 0:
        return None
    u = int(sk.parents[m])
    if u < 0:
        return None
    if not (sk.free[u].all() and not sk.flexion[u] and sk.flexion[m] and sk.free[m, 0]):
        return None
    if sk.axis_child[u] != m or sk.axis_child[m] != e:
        return None
    lu = _along_pole(sk.rest_correction[u] @ sk.offsets[m])
    ll = _along_pole(sk.rest_correction[m] @ sk.offsets[e])
    k = sk.rest_correction[u] @ sk.limit_frames[m]  # M's limit frame in U's twist-free frame
    if lu is None or ll is None or np.linalg.norm(k[:, 2] - [0, 0, 1]) > 1e-9:
        return None
    phi_m = np.radians(sk.rest_state[m, 1])
    bend_az = float(np.arctan2(k[1, 0], k[0, 0]) + phi_m)
    # swivel zero: where the middle joint goes when the limb bends from its rest pose
    # (the elbow backwards, the knee forwards); the rest limb direction where that fails
    rest = np.radians(sk.rest_state[u])
    s0 = swing_twist(rest[0], rest[1], 0.0)
    u0 = s0[:, 2]
    bend = s0 @ direction(np.pi / 2, bend_az)
    ref = -(bend - np.dot(bend, u0) * u0)
    ref /= np.linalg.norm(ref)
    lim = sk.limits[u]
    poly = sphere.PolygonTest(lim.polygon.units, lim.polygon) if lim.polygon is not None else None
    # plain floats: the single-goal solve computes with them (numpy scalars are slower there)
    rad = math.radians
    th = (rad(lim.theta.lo), rad(lim.theta.hi)) if lim.theta is not None else None
    ps = (rad(lim.psi.lo), rad(lim.psi.hi)) if lim.psi is not None else (-math.pi, math.pi)
    m_theta = sk.limits[m].theta
    fl = (float(m_theta.lo), float(m_theta.hi)) if m_theta is not None else None
    return Limb(
        u,
        m,
        e,
        lu,
        ll,
        tuple(sk.chain(sk.names[u])[:-1]),
        bend_az,
        tuple(ref.tolist()),
        tuple(u0.tolist()),
        poly,
        th,
        lim.phi,
        ps,
        fl,
        (sk.names[u], sk.names[m], sk.names[e]),
        (math.cos(bend_az), math.sin(bend_az)),
        None if fl is None else (rad(fl[0]), rad(fl[1])),
        *_edge_tables(poly),
    )


def _edge_tables(poly):
    if poly is None:
        return np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3))
    n = poly.normals
    return n, np.cross(n, poly.a), np.cross(poly.b, n)


# --- the frame the limb hangs from ----------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Hang:
    """The constants of the chain above U (``limb.ancestors``), for :func:`hang_frame`.

    W = L₀S₀C₀ · L₁S₁C₁ ⋯ and F = W·L_U: each C_k·L_(k+1) is folded into one constant matrix
    (``lefts``) and each C_k·offset_(k+1) into one vector (``steps``), so a joint costs two
    3×3 products; ``close`` is C_last·L_U. Matrices as rows of floats (``components``)."""

    joints: tuple[int, ...]
    lefts: tuple
    steps: tuple
    close: tuple
    nexts: tuple[int, ...]  # the joint each step reaches (its offset, and its shift)
    corrections: tuple  # C_k of each link, for shifts


_HANGS: "weakref.WeakKeyDictionary[Limb, Hang]" = weakref.WeakKeyDictionary()


def hang_of(sk: Skeleton, limb: Limb) -> Hang:
    h = _HANGS.get(limb)
    if h is None:
        idx = [int(j) for j in limb.ancestors]
        nexts = idx[1:] + [limb.upper]
        lefts = [
            rows_of(sk.limit_frames[j] if k == 0 else sk.rest_correction[idx[k - 1]] @ sk.limit_frames[j])
            for k, j in enumerate(idx)
        ]
        steps = [tuple(map(float, sk.rest_correction[j] @ sk.offsets[n])) for j, n in zip(idx, nexts)]
        close = sk.rest_correction[idx[-1]] @ sk.limit_frames[limb.upper] if idx else sk.limit_frames[limb.upper]
        h = _HANGS[limb] = Hang(
            tuple(idx),
            tuple(lefts),
            tuple(steps),
            rows_of(close),
            tuple(nexts),
            tuple(rows_of(sk.rest_correction[j]) for j in idx),
        )
    return h


def hang_frame(hang: Hang, root, states, xp, steps=None):
    """U's limit frame in world (rows) and U's world position (a vector), for the root position
    (a vector) and the chain's states (θ, φ, ψ) in radians, one per joint of ``hang.joints``;
    components are floats (``FLOATS``) or arrays (``ARRAYS``). ``steps``: the chain's steps
    when joints are shifted (default ``hang.steps``)."""
    v = None
    p = root
    for left, step, (t, ph, ps) in zip(hang.lefts, hang.steps if steps is None else steps, states):
        s = swing_rows(t, ph, ps, xp)
        v = mat_mul(left, s) if v is None else mat_mul(mat_mul(v, left), s)
        d = mat_vec(v, step)
        p = (p[0] + d[0], p[1] + d[1], p[2] + d[2])
    return (hang.close if v is None else mat_mul(v, hang.close)), p


def parent_frames(sk: Skeleton, limb: Limb, roots, angles, shifts=None):
    """(F, P): U's limit frame in world (N, 3, 3) and U's world position (N, 3).

    Only the chain above U is composed (at most a handful of joints), not the whole figure
    (:func:`hang_frame`, the single-goal solve's own composition, on arrays).
    ``shifts`` (N, J, 3) or (J, 3) cm, optional: per-joint translations added to each joint's
    offset in its parent's frame, P_j = P_parent + W_parent · (offset_j + shift_j) (a capture's
    translating joints); None is no shift."""
    roots = np.asarray(roots, float).reshape(-1, 3)
    angles = np.asarray(angles, float).reshape(len(roots), len(sk), 3)
    h = hang_of(sk, limb)
    a = np.radians(angles[:, list(h.joints)])  # (N, K, 3)
    one = len(roots) == 1  # one pose: floats, where arrays of one row would cost ~5× more
    xp = FLOATS if one else ARRAYS
    part = (lambda x: float(x[0])) if one else (lambda x: x)
    states = [(part(a[:, k, 0]), part(a[:, k, 1]), part(a[:, k, 2])) for k in range(len(h.joints))]
    steps = None
    if shifts is not None:  # C_k · (offset + shift) of each link's next joint
        sh = np.asarray(shifts, float)
        steps = []
        for c, n in zip(h.corrections, h.nexts):
            off = np.broadcast_to(sk.offsets[n] + sh[..., n, :], (len(roots), 3))
            steps.append(mat_vec(c, (part(off[:, 0]), part(off[:, 1]), part(off[:, 2]))))
    f, p = hang_frame(h, (part(roots[:, 0]), part(roots[:, 1]), part(roots[:, 2])), states, xp, steps)
    frames = np.empty((len(roots), 3, 3))
    for r in range(3):
        for c in range(3):
            frames[:, r, c] = f[r][c]
    return frames, (np.array([p]) if one else np.stack(p, axis=-1))


def reach_distance_range(limb: Limb) -> tuple[float, float]:
    """Nearest and farthest goal distances from U the limb reaches within M's flexion limits."""
    lu, ll = limb.upper_length, limb.lower_length
    lo, hi = (0.0, 180.0) if limb.flexion_range is None else limb.flexion_range
    ts = np.radians(np.clip([lo, hi], -180, 180))
    ds = span(lu, ll, ts)
    near = float(ds.min()) if not (lo <= 180 <= hi or lo <= -180) else abs(lu - ll)
    far = lu + ll if lo <= 0 <= hi else float(ds.max())
    return near, far


def limb_or_error(skeleton: Skeleton, joint: str) -> Limb:
    """``limb_of``, raising a clear error when ``joint`` does not end a two-segment limb."""
    limb = limb_of(skeleton, joint)
    if limb is None:
        raise AohmError(f"{joint} does not end a two-segment limb (such as RWRIST via RSHOULDER and RELBOW)")
    return limb
