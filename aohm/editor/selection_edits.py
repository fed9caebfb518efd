"""Edits of several selected joints at once (the views' Shift-click and box select): turning
them together by a ring or R, and mirroring them. Each is one pose edit, so one undo step;
keying and copying the selection use :class:`aohm.editor.commands.KeyJoints` and the pose
clipboard with the selection's joints.
"""

from __future__ import annotations

from aohm.editor.commands import DOF_WORDS, PoseEdit
from aohm.editor.dof_limits import stop_at_limit
from aohm.editor.session import Session
from aohm.errors import AohmError
from aohm.kinematics.support import ground
from aohm.model.limits import DOF_NAMES
from aohm.model.mirror import mirror_pose
from aohm.model.pose import check_state


class TurnJoints(PoseEdit):
    """Turn one degree of freedom (θ, φ or ψ) of several joints, each to its own value (its
    state at the start of the drag plus the turn): each stops at its limit along that degree
    of freedom with the message the panel's sliders give (thesis section 2.3: a joint never
    leaves its limits); joints that lack the degree of freedom are left alone."""

    def __init__(self, session: Session, values: dict, dof, gesture=None, turned: float | None = None):
        sk = session.skeleton
        if dof not in DOF_WORDS:
            raise AohmError(f"unknown degree of freedom {dof!r}: expected θ, φ or ψ")
        k = DOF_WORDS[dof]
        pose = session.pose.copy()
        self.stopped = []
        joints = []
        for joint, value in values.items():
            j = session._joint(joint)
            if not sk.free[j, k]:
                continue
            state = pose.angles[j].copy()
            stop = stop_at_limit(sk, j, state, k, float(value))
            state[k] = float(value) if stop is None else stop.value
            if stop is not None:
                self.stopped.append(stop)
            check_state(sk, j, state)
            pose.angles[j] = state
            joints.append(j)
        if not joints:
            raise AohmError(f"none of the selected joints has {DOF_NAMES[k]}")
        if getattr(session, "keep_support", False):
            pose = ground(sk, session.pose, pose)  # as a slider does: the body stays on its supports
        self.joints_turned, self.dof = joints, k
        self.merge_part = ("turn", tuple(joints), k)
        names = ", ".join(sk.names[j] for j in joints)
        by = "" if turned is None else f" by {turned:+.4g}°"
        super().__init__(session, pose, f"turn {names} {DOF_NAMES[k]}{by}", gesture)
        self.notes.extend(s.message for s in self.stopped)


class MirrorJoints(PoseEdit):
    """Mirror the selection: each selected joint takes the mirror image of its partner's state
    (LSHOULDER takes RSHOULDER's, mirrored; a joint on the middle line its own, mirrored)."""

    def __init__(self, session: Session, joints):
        sk = session.skeleton
        js = sorted({session._joint(j) for j in joints})
        if not js:
            raise AohmError("mirror selection: no joint is selected")
        mirrored = mirror_pose(sk, session.pose, "both")  # MirrorError for a figure without pairs
        after = session.pose.copy()
        refused = []
        for j in js:
            try:
                check_state(sk, j, mirrored.angles[j])
            except AohmError as e:
                refused.append(str(e))
                continue
            after.angles[j] = mirrored.angles[j]
        if len(refused) == len(js):
            raise AohmError("mirror refused: " + "; ".join(refused))
        super().__init__(session, after, f"mirror {', '.join(sk.names[j] for j in js)}")
        self.notes.extend(f"not mirrored: {r}" for r in refused)
