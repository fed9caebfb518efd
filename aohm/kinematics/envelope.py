"""The reach envelope of a wrist or an ankle (thesis chapter 1's ergonomic
motivation): every point the limb's end joint can reach with the rest of the body fixed and
every joint inside its limits — U's limit patch and twist range, M's flexion range.

Membership is the analytic reach itself (``aohm.kinematics.swivel``, thesis section 3.2.1): a
point w (in U's limit frame) is reachable exactly when its elbow circle keeps a feasible swivel
interval (ARC1 ∩ ARC2 non-empty) and M's flexion for |w| is allowed. The set depends only on
the limb's lengths and limits, not on the pose above U, so it is computed once per limb in U's
limit frame and placed in the world by the frame the limb hangs from.

Volume by quadrature over rays from U: directions on a Fibonacci sphere (equal solid angles),
along each ray the reachable distances sampled and every change of membership bisected, so a
ray contributes Σ (b³ − a³)/3 over its reachable intervals [a, b] exactly up to the bisection
(the radial integral carries no sampling error). The ray ends found are the boundary: a point
cloud of the shell for drawing and the bounding box.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np

from aohm.errors import AohmError
from aohm.kinematics.fk import forward_pose
from aohm.kinematics.limb import Limb, limb_of, parent_frames, reach_distance_range
from aohm.kinematics.swivel import cut_circles, elbow_circles
from aohm.model.pose import Pose
from aohm.model.skeleton import Skeleton

#: Rays (directions from U) and samples along each; bisection steps per change of membership.
DIRECTIONS = 1200
SAMPLES = 14
BISECTIONS = 10
#: Directions and step (cm) of the march from the end joint to the boundary (the margin).
MARGIN_DIRECTIONS = 600
MARGIN_STEP = 1.0
MARGIN_REFINE = 200


class EnvelopeError(AohmError):
    """A joint that is not the end of a two-segment limb has no reach envelope here."""


@dataclass(frozen=True, eq=False)
class Envelope:
    """The reach envelope of one limb's end joint, in U's limit frame (cm)."""

    joint: str
    limb: Limb
    volume: float  # cm³
    shell: np.ndarray  # (P, 3) boundary points in U's limit frame
    reach: tuple[float, float]  # nearest and farthest distance from U

    def contains_local(self, points) -> np.ndarray:
        return reachable(self.limb, points)

    def placement(self, skeleton: Skeleton, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """(R (3, 3), origin (3,)): local = Rᵀ·(world − origin) for this pose's body."""
        frames, origin = parent_frames(skeleton, self.limb, pose.root, pose.angles)
        return frames[0], origin[0]

    def to_local(self, skeleton: Skeleton, pose: Pose, points) -> np.ndarray:
        r, o = self.placement(skeleton, pose)
        return (np.asarray(points, float).reshape(-1, 3) - o) @ r

    def world_shell(self, skeleton: Skeleton, pose: Pose) -> np.ndarray:
        r, o = self.placement(skeleton, pose)
        return self.shell @ r.T + o

    def contains(self, skeleton: Skeleton, pose: Pose, points) -> np.ndarray:
        """Which world points (N, 3) the end joint reaches from this pose's body."""
        return reachable(self.limb, self.to_local(skeleton, pose, points))

    def bounds(self, skeleton: Skeleton, pose: Pose) -> np.ndarray:
        """[[x0, y0, z0], [x1, y1, z1]] of the shell placed by the pose."""
        w = self.world_shell(skeleton, pose)
        return np.stack([w.min(axis=0), w.max(axis=0)])

    def margin(self, skeleton: Skeleton, pose: Pose) -> float:
        """Distance (cm) from the end joint as posed to the envelope's boundary: positive
        inside, negative outside."""
        end = self.to_local(skeleton, pose, _end_position(skeleton, self.limb, pose))[0]
        return boundary_distance(self.limb, end, self.reach[1])


_CACHE: "weakref.WeakKeyDictionary[Skeleton, dict]" = weakref.WeakKeyDictionary()


def envelope_limb(skeleton: Skeleton, joint: str) -> Limb:
    limb = limb_of(skeleton, joint)  # UnknownJoint for a name the figure lacks
    if limb is None:
        raise EnvelopeError(
            f"{joint} is not the end of a two-segment limb (a wrist or an ankle: "
            "RWRIST via RSHOULDER and RELBOW); it has no reach envelope"
        )
    return limb


def envelope_of(skeleton: Skeleton, joint: str) -> Envelope:
    """The envelope of ``joint`` (computed once per figure and joint)."""
    cache = _CACHE.setdefault(skeleton, {})
    if joint not in cache:
        limb = envelope_limb(skeleton, joint)
        cache[joint] = compute_envelope(joint, limb)
    return cache[joint]


# --- membership: the analytic reach -----------------------------------------------------------
def reachable(limb: Limb, points) -> np.ndarray:
    """(N,) bool: which points (N, 3) in U's limit frame the end joint reaches in limits."""
    w = np.asarray(points, float).reshape(-1, 3)
    ok = _reachable(limb, w, 1.0)
    lo = -np.inf if limb.flexion_range is None else limb.flexion_range[0]
    if lo < 0:  # a joint that bends both ways: either bend will do
        ok |= _reachable(limb, w, -1.0)
    return ok


def _reachable(limb: Limb, w: np.ndarray, bend: float) -> np.ndarray:
    out = np.zeros(len(w), bool)
    for a in range(0, len(w), 8192):  # blocks keep the pieces' temporaries small
        chunk = w[a : a + 8192]
        c = elbow_circles(limb, chunk, np.full(len(chunk), bend))
        out[a : a + 8192] = cut_circles(limb, c, np.zeros(len(chunk))).feasible.any(axis=1)
    return out


# --- the volume and the shell -----------------------------------------------------------------
def fibonacci_directions(n: int) -> np.ndarray:
    """n unit vectors spread evenly over the sphere, each standing for 4π/n steradians."""
    k = np.arange(n) + 0.5
    z = 1.0 - 2.0 * k / n
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    a = np.pi * (3.0 - np.sqrt(5.0)) * k
    return np.stack([r * np.cos(a), r * np.sin(a), z], axis=1)


def ray_intervals(
    limb: Limb, dirs: np.ndarray, near: float, far: float, samples: int = SAMPLES, bisections: int = BISECTIONS
):
    """Reachable distance intervals along each ray: (ray index, start, stop) arrays."""
    eps = 1e-9 * max(far, 1.0)
    d = np.linspace(near + eps, far - eps, samples)
    n = len(dirs)
    inside = reachable(limb, (dirs[:, None, :] * d[None, :, None]).reshape(-1, 3)).reshape(n, samples)
    # every change of membership between two samples, bisected to the boundary
    ray, k = np.nonzero(inside[:, 1:] != inside[:, :-1])
    lo, hi = d[k].copy(), d[k + 1].copy()
    lo_in = inside[ray, k]
    for _ in range(bisections):
        mid = (lo + hi) / 2
        m_in = reachable(limb, dirs[ray] * mid[:, None])
        same = m_in == lo_in
        lo = np.where(same, mid, lo)
        hi = np.where(same, hi, mid)
    cut = (lo + hi) / 2
    # a ray's intervals: open at the first sample if inside, closed at each cut, at the far end
    starts = [np.flatnonzero(inside[:, 0])]
    start_d = [np.full(len(starts[0]), near)]
    stop_r, stop_d = [np.flatnonzero(inside[:, -1])], [np.full(int(inside[:, -1].sum()), far)]
    entering = ~lo_in
    starts.append(ray[entering])
    start_d.append(cut[entering])
    stop_r.append(ray[~entering])
    stop_d.append(cut[~entering])
    sr, sd = np.concatenate(starts), np.concatenate(start_d)
    er, ed = np.concatenate(stop_r), np.concatenate(stop_d)
    so, eo = np.lexsort((sd, sr)), np.lexsort((ed, er))
    return sr[so], sd[so], ed[eo]  # the n-th start of a ray pairs with its n-th stop


def compute_envelope(joint: str, limb: Limb, directions: int = DIRECTIONS, samples: int = SAMPLES) -> Envelope:
    """The envelope of ``limb`` computed afresh (``envelope_of`` keeps one per figure and joint):
    its volume by quadrature over ``directions`` rays, ``samples`` distances each, and its shell."""
    near, far = reach_distance_range(limb)
    dirs = fibonacci_directions(directions)
    ray, a, b = ray_intervals(limb, dirs, near, far, samples)
    volume = float((4 * np.pi / directions) * np.sum((b**3 - a**3) / 3.0))
    shell = np.concatenate([dirs[ray] * a[:, None], dirs[ray] * b[:, None]])
    return Envelope(joint, limb, volume, shell, (near, far))


def envelope_volume(limb: Limb, directions: int, samples: int) -> float:
    """The quadrature at another resolution (convergence checks)."""
    return compute_envelope("", limb, directions, samples).volume


# --- distance to the boundary -------------------------------------------------------------------
def boundary_distance(limb: Limb, point, far: float) -> float:
    """Signed distance (cm) from ``point`` (U's limit frame) to the envelope's boundary:
    the shortest march from the point to a change of membership, over rays in every
    direction (refined around the best one); positive inside."""
    p = np.asarray(point, float).reshape(3)
    inside = bool(reachable(limb, p[None])[0])
    dirs = fibonacci_directions(MARGIN_DIRECTIONS)
    t = _first_change(limb, p, dirs, inside, 2.0 * far + np.linalg.norm(p))
    best = dirs[int(np.argmin(t))]
    # a cone of directions around the best one: the nearest boundary point is rarely on a ray
    rng = np.random.default_rng(0)
    tilt = rng.normal(size=(MARGIN_REFINE, 3)) * 0.12
    near_dirs = best + tilt - (tilt @ best)[:, None] * best
    near_dirs /= np.linalg.norm(near_dirs, axis=1, keepdims=True)
    t2 = _first_change(limb, p, near_dirs, inside, float(t.min()) + 2 * MARGIN_STEP)
    d = float(min(t.min(), t2.min()))
    return d if inside else -d


def _first_change(limb: Limb, p: np.ndarray, dirs: np.ndarray, inside: bool, limit: float) -> np.ndarray:
    """Distance along each direction to the first point whose membership differs from p's, for
    the rays that change within the first step where any does (the others: inf) — all the
    nearest boundary needs."""
    n = len(dirs)
    t = np.full(n, np.inf)
    todo = np.arange(n)
    lo = np.zeros(n)
    step = MARGIN_STEP
    s = step
    while len(todo) and s <= limit + step:
        changed = reachable(limb, p + dirs[todo] * s) != inside
        hit = todo[changed]
        t[hit] = s
        lo[hit] = s - step
        todo = todo[~changed]
        s += step
        if len(hit):  # the rays still marching change farther out: none of them is the nearest
            break
    hit = np.flatnonzero(np.isfinite(t))
    a, b = lo[hit], t[hit]
    for _ in range(BISECTIONS + 4):
        mid = (a + b) / 2
        same = reachable(limb, p + dirs[hit] * mid[:, None]) == inside
        a = np.where(same, mid, a)
        b = np.where(same, b, mid)
    t[hit] = (a + b) / 2
    return t


def _end_position(skeleton: Skeleton, limb: Limb, pose: Pose) -> np.ndarray:
    return forward_pose(skeleton, pose).positions[limb.end]
