"""Mirror a pose left ↔ right through the figure's symmetry plane.

The plane is x = x₀ of the root's rest position (x = 0 for the default figure: +X is the
figure's left, docs/design.md section 3). Reflection M = diag(−1, 1, 1) about it maps a world pose
to another pose of the same figure when every joint j has a partner k (itself on the plane)
whose rest position and limit frame are j's mirrored. With L_j the limit frames,

    K_j = L_kᵀ · M · L_j

is the reflection of j's limit frame onto k's; it keeps the pole (K z = z) and mirrors the
azimuth about some meridian γ (K = Rz(γ)·D·Rz(−γ), D = diag(1, −1, 1)). Then, since
K·S(θ, φ, ψ)·K = S(θ, 2γ − φ, −ψ) for the swing-twist S of docs/design.md section 3, the local
rotation M·R_j·M of the mirrored figure is k's rotation at (θ, 2γ − φ, −ψ) — a sign change
per angle, exact, no matrix round trip. For the default figure γ = 0 everywhere: (θ, −φ, −ψ).

Pairs come from the names (L…/R…, Left…/Right…, …_L/…_R, also after a 'namespace:' prefix)
and, for captures named otherwise, from the structure: two children of partner parents whose
rest positions mirror each other.

A body held by a still ``Root`` (a game-engine capture: the hips slide below it) is
mirrored through its own plane, the x of the hips at rest, not the Root's: the Root and the
joints between it and the hips stay as they are, and the hips take the mirror image of their
world rotation and place, M·W·M and c + M·(P − c), written back as their local state and shift.
"""

from __future__ import annotations

import re
import weakref
from dataclasses import dataclass

import numpy as np

from aohm.errors import AohmError
from aohm.model.limits import on_range_branch, wrap_degrees
from aohm.model.pose import Pose, check_state, joint_limit_mask
from aohm.model.rotation import joint_rotation, joint_states, swing_twist, swing_twist_angles
from aohm.model.skeleton import Skeleton, body_hub

SIDES = ("left", "right", "both")
#: Rest positions of partners may differ from exact mirror images by this fraction of the
#: figure's height (a capture's two legs are never measured alike); the default figure is exact.
POSITION_TOLERANCE = 0.02
#: Limit frames must mirror to this (the pole and the zero azimuth are file data, not measured).
FRAME_TOLERANCE = 1e-6


class MirrorError(AohmError):
    """A figure that cannot be mirrored (no pairs, a joint without a partner, frames that do
    not mirror)."""


@dataclass(frozen=True, eq=False)
class Symmetry:
    """How a figure maps onto its mirror image."""

    partner: np.ndarray  # (J,) the mirror joint of each joint (itself on the plane)
    side: np.ndarray  # (J,) +1 left (x > x₀), −1 right, 0 on the plane
    plane_x: float  # x₀ of the plane x = x₀
    phi_axis: np.ndarray  # (J,) 2γ in degrees: φ' = 2γ − φ on the partner
    general: np.ndarray  # (J,) poles that do not mirror: the rotation is mirrored instead
    reflections: np.ndarray  # (J, 3, 3) K_j = L_kᵀ·M·L_j
    effector_partner: np.ndarray  # (E,) the mirror end-effector of each end-effector
    hub: int  # the joint the body hangs from (aohm.model.skeleton.body_hub)
    held: np.ndarray  # (J,) the joints above the hub, which hold it and stay as they are

    @property
    def pairs(self) -> list[tuple[int, int]]:
        return [(int(j), int(k)) for j, k in enumerate(self.partner) if self.side[j] > 0]


_CACHE: "weakref.WeakKeyDictionary[Skeleton, Symmetry | MirrorError]" = weakref.WeakKeyDictionary()


def _name_partner(name: str, names: set[str]) -> str | None:
    """The other side's name by the usual conventions, if the figure has it."""
    candidates = []
    for left, right in (("Left", "Right"), ("LEFT", "RIGHT"), ("left", "right")):
        if left in name:
            candidates.append(name.replace(left, right, 1))
        if right in name:
            candidates.append(name.replace(right, left, 1))
    # a single L/R letter: leading (after an optional 'namespace:'), or a _L / .L / _l suffix
    m = re.match(r"^((?:.*[:|])?)([LRlr])(?=[A-Z0-9_.\-]|$)(.*)$", name)
    if m:
        swap = {"L": "R", "R": "L", "l": "r", "r": "l"}[m.group(2)]
        candidates.append(m.group(1) + swap + m.group(3))
    m = re.match(r"^(.*[_.\-])([LRlr])$", name)
    if m:
        candidates.append(m.group(1) + {"L": "R", "R": "L", "l": "r", "r": "l"}[m.group(2)])
    for c in candidates:
        if c != name and c in names:
            return c
    return None


def symmetry_of(skeleton: Skeleton) -> Symmetry:
    """The figure's left-right pairs and limit-frame reflections (computed once per figure);
    :class:`MirrorError` when it has no mirror image."""
    got = _CACHE.get(skeleton)
    if got is None:
        try:
            got = _find_symmetry(skeleton)
        except MirrorError as e:
            got = e
        _CACHE[skeleton] = got
    if isinstance(got, MirrorError):
        raise got
    return got


def _find_symmetry(sk: Skeleton) -> Symmetry:
    n = len(sk)
    hub = body_hub(sk)
    held = np.zeros(n, bool)
    j = sk.parents[hub]
    while j >= 0:
        held[j] = True
        j = sk.parents[j]
    x0 = float(sk.rest_positions[hub, 0])
    mirror = np.array([-1.0, 1.0, 1.0])
    pos = sk.rest_positions
    tol = POSITION_TOLERANCE * max(sk.height, 1e-9)
    offside = pos[:, 0] - x0
    partner = np.full(n, -1, int)
    partner[held] = np.flatnonzero(held)  # the holders are their own partners, wherever they stand
    names = set(sk.names)
    for j, name in enumerate(sk.names):
        other = _name_partner(name, names) if not held[j] else None
        if other is not None and not held[sk.index[other]]:
            k = sk.index[other]
            if _name_partner(other, names) == name:
                partner[j], partner[k] = k, j
    # by structure (captures): children of partner parents at mirrored rest positions
    for j in range(n):  # topological order: parents are settled first
        if partner[j] >= 0 or abs(offside[j]) <= 1e-9 * max(sk.height, 1.0):
            continue
        p = sk.parents[j]
        if p < 0:
            continue
        pp = partner[p] if partner[p] >= 0 else (p if abs(offside[p]) <= tol else -1)  # a spine joint: itself
        if pp < 0:
            continue
        cands = [k for k in sk.children[pp] if partner[k] < 0 and k != j]
        if not cands:
            continue
        gaps = [np.linalg.norm((pos[k] - [x0, 0, 0]) - mirror * (pos[j] - [x0, 0, 0])) for k in cands]
        best = int(np.argmin(gaps))
        if gaps[best] <= tol:
            partner[j], partner[cands[best]] = cands[best], j
    if not (partner[~held] >= 0).any():
        raise MirrorError(
            "the figure has no left/right pairs to mirror (names L…/R…, Left…/Right… or mirror-image limbs)"
        )
    for j in np.flatnonzero(partner < 0):
        if abs(offside[j]) > tol:
            raise MirrorError(f"{sk.names[j]} has no mirror partner on the other side of x = {x0:g}")
        partner[j] = j
    side = np.where(partner == np.arange(n), 0, np.sign(offside)).astype(int)
    for j in range(n):  # partners on the plane itself (a capture's collars): the names decide
        k = partner[j]
        if k != j and side[j] == side[k] and abs(offside[j]) <= tol and abs(offside[k]) <= tol:
            side[j] = 1 if re.search(r"left|^(?:.*[:|])?[Ll](?=[A-Z0-9_.\-])|[_.\-][Ll]$", sk.names[j], re.I) else -1
            side[k] = -side[j]
    phi_axis = np.zeros(n)
    general = np.zeros(n, bool)
    reflections = np.empty((n, 3, 3))
    for j in range(n):
        k = partner[j]
        if held[j]:
            reflections[j] = np.diag(mirror)
            continue
        gap = np.linalg.norm((pos[k] - [x0, 0, 0]) - mirror * (pos[j] - [x0, 0, 0]))
        if gap > tol:
            raise MirrorError(
                f"{sk.names[j]} and {sk.names[k]} are not mirror images ({gap:.3g} cm apart after reflection)"
            )
        if k != j and side[j] == side[k] != 0:
            raise MirrorError(f"{sk.names[j]} and {sk.names[k]} lie on the same side of x = {x0:g}")
        kf = sk.limit_frames[k].T @ (mirror[:, None] * sk.limit_frames[j])
        reflections[j] = kf
        if abs(kf[2, 2] - 1.0) > FRAME_TOLERANCE or np.abs(kf[:2, 2]).max() > FRAME_TOLERANCE:
            # the poles do not mirror (a capture's rest pose is never symmetric): the rotation
            # itself is mirrored, M·R·M, and read back as angles — not for a flexion joint,
            # whose one angle cannot take an arbitrary rotation
            if sk.flexion[j] or sk.flexion[k]:
                raise MirrorError(
                    f"the limit frames of {sk.names[j]} and {sk.names[k]} are not mirror images (their poles differ)"
                )
            general[j] = True
            continue
        two_gamma = float(np.degrees(np.arctan2(kf[1, 0], kf[0, 0])))
        if abs(two_gamma - round(two_gamma)) < 1e-9:  # file data: 0 or 180, kept exact
            two_gamma = float(round(two_gamma))
        phi_axis[j] = two_gamma
        if sk.flexion[j]:
            want = two_gamma - sk.rest_state[j, 1]
            if abs(wrap_degrees(want - sk.rest_state[k, 1])) > 1e-6:
                raise MirrorError(f"the flexion planes of {sk.names[j]} and {sk.names[k]} are not mirror images")
    eff = {int(j): e for e, j in enumerate(sk.effector_joints)}
    eff_partner = np.array([eff.get(int(partner[j]), e) for e, j in enumerate(sk.effector_joints)], int)
    return Symmetry(partner, side, x0, phi_axis, general, reflections, eff_partner, hub, held)


def _mirrored_states(sk: Skeleton, sym: Symmetry, angles: np.ndarray) -> np.ndarray:
    """(…, J, 3): the state each joint takes in the mirror image (joint k gets its partner's
    state reflected)."""
    src = angles[..., sym.partner, :]
    axis = sym.phi_axis[sym.partner]
    out = np.empty_like(src)
    out[..., 0] = src[..., 0]
    phi = axis - src[..., 1] + 0.0  # + 0.0: no '-0' in the files
    psi = -src[..., 2] + 0.0
    for k in range(len(sk)):
        lim = sk.limits[k]
        out[..., k, 1] = on_range_branch(phi[..., k], lim.phi)  # as the reach solver writes them
        out[..., k, 2] = on_range_branch(psi[..., k], lim.psi)
    for k in np.flatnonzero(sym.general[sym.partner]).tolist():
        out[..., k, :] = _mirrored_rotation(sk, sym, int(sym.partner[k]), int(k), angles[..., sym.partner[k], :])
    fixed = ~sk.free
    out[..., fixed] = sk.rest_state[fixed]
    out[..., sym.held, :] = angles[..., sym.held, :]
    return out


def _mirrored_rotation(sk: Skeleton, sym: Symmetry, j: int, k: int, states) -> np.ndarray:
    """k's states (…, 3) for j's mirrored: S_k = K·S_j·S0_jᵀ·Kᵀ·S0_k (from M·R_j·M = R_k
    with R = L·S·S0ᵀ·Lᵀ), read back as swing-twist angles."""
    s = np.radians(np.asarray(states, float))
    kf = sym.reflections[j]
    s0j = swing_twist(*np.radians(sk.rest_state[j]))
    s0k = swing_twist(*np.radians(sk.rest_state[k]))
    m = kf @ swing_twist(s[..., 0], s[..., 1], s[..., 2]) @ (s0j.T @ kf.T @ s0k)
    t, p, q = (np.degrees(a) for a in swing_twist_angles(m))
    lim = sk.limits[k]
    p = on_range_branch(p, lim.phi)
    return np.stack([t, p, on_range_branch(q, lim.psi)], axis=-1)


def _changed_joints(skeleton: Skeleton, side: str) -> tuple[Symmetry, np.ndarray]:
    """The figure's symmetry and (J,) which joints a mirror of ``side`` writes: every joint
    for ``both``, else the joints of the other side (the source side and the plane stay)."""
    if side not in SIDES:
        raise MirrorError(f"side must be left, right or both, not {side!r}")
    sym = symmetry_of(skeleton)
    if side == "both":
        return sym, np.ones(len(skeleton), bool)
    return sym, sym.side == -(1 if side == "left" else -1)


def mirror_motion(skeleton: Skeleton, roots, angles, shifts=None, side: str = "both"):
    """Mirror roots (F, 3), angles (F, J, 3) (degrees) and sliding joints' shifts (F, J, 3)
    or None: ``both`` reflects the whole pose; ``left`` copies the left side's mirror image
    onto the right (the left side, the joints on the plane and the body's position stay),
    ``right`` the other way. Returns new (roots, angles, shifts); a mirrored state outside its
    joint's limits (a figure with unequal limits) raises :class:`~aohm.errors.LimitViolation`
    and nothing is returned."""
    sym, change = _changed_joints(skeleton, side)
    roots = np.array(roots, float).reshape(-1, 3)
    angles = np.array(angles, float).reshape(len(roots), len(skeleton), 3)
    shifts = None if shifts is None else np.array(shifts, float).reshape(len(roots), len(skeleton), 3)
    if shifts is None and sym.held.any():  # a held body's pose without shifts: none slid
        shifts = np.zeros_like(angles)
    out = angles.copy()
    out[:, change] = _mirrored_states(skeleton, sym, angles)[:, change]
    out_shifts = None
    if shifts is not None:
        # j's new shift is M·s of its partner k: at rest every body frame is the world's, and
        # the mirrored figure's local rotations are M·R·M, so a shift seen in the world as W·s
        # mirrors to M·W·s = (M·W·M)·(M·s)
        out_shifts = shifts.copy()
        mirrored = shifts[:, sym.partner, :] * np.array([-1.0, 1.0, 1.0])
        out_shifts[:, change] = mirrored[:, change]
    if side == "both":
        if sym.held.any():
            assert out_shifts is not None  # a held body's pose has shifts (zeros when given none, above)
            out[:, sym.hub], out_shifts[:, sym.hub] = _mirrored_hub(skeleton, sym, roots, angles, shifts)
        else:
            roots = roots.copy()
            roots[:, 0] = 2 * sym.plane_x - roots[:, 0]
    for k in np.flatnonzero(change):
        bad = ~joint_limit_mask(skeleton, int(k), out[:, k])
        if bad.any():
            f = int(np.argmax(bad))
            check_state(skeleton, int(k), out[f, k])  # raises with the limit's words
    return roots, out, out_shifts


def _mirrored_hub(sk: Skeleton, sym: Symmetry, roots, angles, shifts):
    """The hub's (F, 3) states and (F, 3) shift when the joints above it hold still in the
    mirror: its world rotation becomes M·W·M and its place c + M·(P − c), c on the plane, read
    back through the holders' frame W_p, P_p (which the mirror leaves as they are):
    R' = W_pᵀ·M·W_hub·M, s' = W_pᵀ·(P' − P_p) − offset."""
    m = np.diag([-1.0, 1.0, 1.0])
    chain = []
    j = int(sk.parents[sym.hub])
    while j >= 0:
        chain.append(j)
        j = int(sk.parents[j])
    w = np.broadcast_to(np.eye(3), (len(roots), 3, 3))
    p = np.array(roots, float)
    for j in reversed(chain):  # root first, as forward kinematics goes
        if sk.parents[j] >= 0:
            p = p + np.einsum("fab,fb->fa", w, sk.offsets[j] + shifts[:, j])
        w = w @ joint_rotation(sk, j, angles[:, j])
    hub = sym.hub
    place = p + np.einsum("fab,fb->fa", w, sk.offsets[hub] + shifts[:, hub])
    turn = w @ joint_rotation(sk, hub, angles[:, hub])
    c = np.array([sym.plane_x, 0.0, 0.0])
    wt = np.swapaxes(w, -1, -2)
    local = wt @ (m @ turn @ m)
    states = joint_states(sk, hub, local)
    lim = sk.limits[hub]
    states[:, 1] = on_range_branch(states[:, 1], lim.phi)
    states[:, 2] = on_range_branch(states[:, 2], lim.psi)
    fixed = ~sk.free[hub]
    states[:, fixed] = sk.rest_state[hub, fixed]
    shift = np.einsum("fab,fb->fa", wt, c + (place - c) @ m - p) - sk.offsets[hub]
    return states, shift


def mirror_arrays(skeleton: Skeleton, roots, angles, side: str = "both"):
    """:func:`mirror_motion` of a figure without sliding joints: (roots, angles)."""
    if skeleton.translating.any():
        raise ValueError("the figure has sliding joints: mirror_motion mirrors their shifts with the states")
    roots, angles, _ = mirror_motion(skeleton, roots, angles, None, side)
    return roots, angles


def mirror_pose(skeleton: Skeleton, pose: Pose, side: str = "both") -> Pose:
    shifts = None if pose.shifts is None else pose.shifts[None]
    roots, angles, shifts = mirror_motion(skeleton, pose.root, pose.angles, shifts, side)
    return Pose(roots[0], angles[0], None if shifts is None else shifts[0])


def mirror_joint_names(skeleton: Skeleton, names) -> list[str]:
    """The partners of the named joints (what a flipped paste of them lands on)."""
    sym = symmetry_of(skeleton)
    return [skeleton.names[sym.partner[skeleton.joint_index(n)]] for n in names]
