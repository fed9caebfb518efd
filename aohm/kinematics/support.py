"""Grounded poses: the body placed so that what supports it stays on the floor.

A pose made by changing joint states (a menu command, a drag) moves the body's points about the
root, which stays where it was: a knee bent while standing sinks the feet under the floor. The
animator means the reverse — the feet stay on the floor and the body comes down. So after a
change the body is moved (the root translated, nothing turned) so that

* the lowest of the **supporting points** rests on the floor (no support under it, at least one
  on it) — unless another part of the body would then be under the floor: the body rests on
  what is lowest, so it is raised until nothing is under the floor; and
* the supports that were on the floor before the change and are on it after keep their place
  on it (the mean of their horizontal moves is undone): the feet of a crouch stay where they
  stood, the left foot of a kneel is where the standing left foot was.

A support is named by a joint or an end-effector. A joint supports with its segment: the lowest
of the joint itself and the ends of the segments it moves directly (its child joints and its own
end-effectors) — ``LANKLE`` is the foot (the ankle and the toe), ``RKNEE`` the shank (the knee
and the ankle). An end-effector (``LANKLE.end``) is that one point. Joint centres lie inside the
body, so a knee "on the floor" is its centre a few cm above it (the default figure's kneeling
knee: 7 cm); the lowest point is what is put on the floor.
"""

from __future__ import annotations

import numpy as np

from aohm.errors import UnknownJoint
from aohm.kinematics.fk import forward_pose
from aohm.model.pose import Pose
from aohm.model.skeleton import Skeleton

#: The floor's height (docs/design.md section 3: Y up, the floor at y = 0).
FLOOR = 0.0
#: A support point this close to the floor (cm) is on it (a joint centre: this plus half its segment's
#: thickness, see :func:`floor_supports`).
ON_FLOOR = 2.0
UP = 1


def support_indices(skeleton: Skeleton, name: str) -> np.ndarray:
    """Indices into the points array of :func:`pose_points` (joints, then end-effectors) that make
    up support ``name``; UnknownJoint when the figure has no such joint or end-effector."""
    n = len(skeleton)
    if name in skeleton.effector_names:
        return np.array([n + list(skeleton.effector_names).index(name)])
    j = skeleton.joint_index(name)  # raises UnknownJoint naming the figure's joints
    kids = [int(c) for c in skeleton.children[j]]
    ends = [n + e for e, ej in enumerate(skeleton.effector_joints) if int(ej) == j]
    return np.array([j, *kids, *ends])


def support_names(skeleton: Skeleton) -> tuple[str, ...]:
    """Every name a support may use: the joints, then the end-effectors."""
    return tuple(skeleton.names) + tuple(skeleton.effector_names)


def pose_points(skeleton: Skeleton, pose: Pose) -> np.ndarray:
    """(J + E, 3) world points of a pose: its joints, then its end-effectors."""
    posed = forward_pose(skeleton, pose)
    return np.concatenate([posed.positions, posed.effectors])


def lowest_points(points: np.ndarray, groups) -> np.ndarray:
    """(S, 3): the lowest point of each support (``groups``: index arrays into ``points``)."""
    return np.stack([points[g][np.argmin(points[g][:, UP])] for g in groups])


def support_move(
    skeleton: Skeleton, before: Pose, after: Pose, names, floor: float = FLOOR, on_floor: float = ON_FLOOR
) -> np.ndarray:
    """(3,) the translation that puts ``after`` on the supports ``names`` (see the module's
    docstring); ``before`` is the pose before the change."""
    if not names:
        return np.zeros(3)
    groups = [support_indices(skeleton, n) for n in names]
    was = lowest_points(pose_points(skeleton, before), groups)
    every = pose_points(skeleton, after)
    now = lowest_points(every, groups)
    move = np.zeros(3)
    move[UP] = max(floor - now[:, UP].min(), floor - every[:, UP].min())
    landed = now[:, UP] + move[UP] - floor <= on_floor
    kept = (np.abs(was[:, UP] - floor) <= on_floor) & landed
    if kept.any():
        d = (was[kept] - now[kept]).mean(axis=0)
        move[0], move[2] = d[0], d[2]
    return move


def on_supports(
    skeleton: Skeleton, before: Pose, after: Pose, names, floor: float = FLOOR, on_floor: float = ON_FLOOR
) -> Pose:
    """A copy of ``after`` moved onto its supports ``names`` (nothing turned)."""
    out = after.copy()
    out.root = np.asarray(after.root, float) + support_move(skeleton, before, after, names, floor, on_floor)
    return out


def floor_supports(skeleton: Skeleton, pose: Pose, floor: float = FLOOR, on_floor: float = ON_FLOOR) -> tuple[str, ...]:
    """The joints whose support touches the floor in ``pose`` (the feet of a standing figure, the
    knee of a kneeling one): what a free-form edit keeps on the floor when nobody said what
    supports the body. A joint centre lies inside its segment, so it touches when it is within
    ``on_floor`` plus half its segment's thickness of the floor; an end-effector when it is
    within ``on_floor``. A joint whose segment reaches the floor only through a child joint that
    supports itself (the knee above a standing ankle) is left to that child."""
    pts = pose_points(skeleton, pose)
    radius = np.concatenate([_radii(skeleton), np.zeros(len(skeleton.effector_names))])
    out = []
    for name in skeleton.names:
        g = support_indices(skeleton, name)
        r = np.where(g < len(skeleton), radius[skeleton.joint_index(name)], 0.0)
        if len(g) > 1 and (pts[g][:, UP] - r - floor).min() <= on_floor:
            out.append(name)
    return tuple(n for n in out if not _above(skeleton, n, out))


def kept_points(skeleton: Skeleton, pose: Pose, moving: str, floor: float = FLOOR) -> tuple[str, ...]:
    """The points (joint and end-effector names) of the supports on the floor in ``pose`` that a
    positioning of ``moving`` keeps where they are: every support but the one ``moving`` is part
    of (positioning a foot moves that foot; the other one still holds the body)."""
    n = len(skeleton)
    names = support_names(skeleton)
    out: list[str] = []
    for support in floor_supports(skeleton, pose, floor):
        points = [names[i] for i in support_indices(skeleton, support)]
        if moving not in points:
            out += [p for p in points if p not in out]
    # a joint's children count as its segment's points; the positioned one never is kept
    return tuple(p for p in out if p != moving and (p in skeleton.effector_names or skeleton.joint_index(p) < n))


#: A kept support point that moves less than this (cm) has stayed where it was.
KEPT = 0.05


def position_on_supports(skeleton: Skeleton, pose: Pose, joint: str, goal, *, keep=(), **options):
    """POSITION that keeps the body on what holds it up (the editor's Keep support): the joint's
    own solution when it leaves the supports on the floor where they are (a hand's reach moves
    only the arm, reached or not), else the solution that keeps their points in place (the
    waist positioned lower bends the legs over planted feet; a foot positioned moves while the
    other holds the body). ``options`` are :func:`aohm.kinematics.positioning.position_joint`'s."""
    # deferred: positioning is above this module's other users (the command language)
    from aohm.kinematics.positioning import position_joint

    first = position_joint(skeleton, pose, joint, goal, keep=keep, **options)
    held = [p for p in kept_points(skeleton, pose, joint) if p not in keep]
    if not held:
        return first
    names = support_names(skeleton)
    idx = [names.index(p) for p in held]
    moved = np.linalg.norm(pose_points(skeleton, first.pose)[idx] - pose_points(skeleton, pose)[idx], axis=1)
    if moved.max() <= KEPT:
        return first
    if options.get("quick") and options.get("best_effort"):
        # a drag's live preview: a few least-squares steps (0.5–2 s in full while the mouse
        # moves); the release solves in full, as for any goal the preview did not reach
        from aohm.kinematics.positioning import QUICK_DLS, _by_dls

        return _by_dls(
            skeleton, pose, {joint: np.asarray(goal, float)}, None, (*keep, *held), True, iterations=QUICK_DLS
        )
    return position_joint(skeleton, pose, joint, goal, keep=(*keep, *held), **options)


def _radii(skeleton: Skeleton) -> np.ndarray:
    """(J,) half the thinner side of each joint's segment box (cm)."""
    return 0.5 * np.asarray(skeleton.segment_shapes, float).min(axis=1)


def _above(skeleton: Skeleton, name: str, supports) -> bool:
    """Whether one of ``name``'s child joints is itself among ``supports``."""
    j = skeleton.joint_index(name)
    return any(skeleton.names[int(c)] in supports for c in skeleton.children[j])


def ground(skeleton: Skeleton, before: Pose, after: Pose, supports=None, floor: float = FLOOR) -> Pose:
    """``after`` kept on the floor: on ``supports`` when given, else on the joints that touched the
    floor in ``before`` (:func:`floor_supports`); a body that touched nothing is left as it is."""
    names = floor_supports(skeleton, before, floor) if supports is None else tuple(supports)
    return on_supports(skeleton, before, after, names, floor) if names else after.copy()


__all__ = [
    "FLOOR",
    "ON_FLOOR",
    "UnknownJoint",
    "support_indices",
    "support_names",
    "support_move",
    "on_supports",
    "floor_supports",
    "ground",
    "kept_points",
    "position_on_supports",
]
