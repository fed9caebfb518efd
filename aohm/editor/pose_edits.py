"""Pose edits: the frame under consideration gets a new pose (which makes it a key-frame, or
keys the joints it changes): ROTATE-JOINT, TRANSLATE-BODY, INIT-FRAME, POSITION-JOINT and a menu
command (thesis section 3.2.3, Appendix B)."""

from __future__ import annotations

import numpy as np

from aohm.editor.command import Command
from aohm.editor.dof_limits import stop_at_limit as stop
from aohm.editor.session import Session, new_revision
from aohm.errors import AohmError, Unreachable
from aohm.kinematics.free_limb import free_swivel_circle
from aohm.kinematics.positioning import position_joint
from aohm.kinematics.reach import limb_of, swivel_circle
from aohm.kinematics.support import ground, position_on_supports
from aohm.model.film import Film
from aohm.model.limits import DOF_NAMES
from aohm.model.pose import Pose, check_state
from aohm.motion import apply_command
from aohm.motion.operations import check_place
from aohm.policy import MAX_ANGLE


DOF_WORDS = {"theta": 0, "θ": 0, "phi": 1, "φ": 1, "psi": 2, "ψ": 2, 0: 0, 1: 1, 2: 2}


class PoseEdit(Command):
    """Replace the pose of the frame under consideration (which becomes a key-frame)."""

    def __init__(self, session: Session, after: Pose, label: str, gesture=None):
        self.session = session
        self.frame = session.current
        self.before = session.pose.copy()
        self.before_key = session.film.is_key(self.frame) if self.frame else None
        if after.shifts is None and self.before.shifts is not None:
            # kinematics turns joints and moves the body; how a capture's joints slide stays
            after = Pose(after.root, after.angles, self.before.shifts.copy())
        self.after = after
        #: "Key changed joints" (or a frame that already holds joints' own keys): on a frame
        #: that is not a whole key, only the joints this edit changes get keys of their own
        #: (the root's move keys the root joint); None: the frame becomes a whole key
        #: (SAVE-FRAME's way, the thesis's)
        self.joints = None
        if (
            self.frame is not None
            and not self.before_key
            and (session.key_changed_only or session.film.joint_keys[self.frame - 1].any())
        ):
            # a frame that holds joints' own keys stays one: the edit keys what it changes
            self.joints = after.changed_joints(self.before)
        self.label = label
        self.gesture = gesture
        self.before_revision = session.revision
        self.after_revision = new_revision()
        self.notes: list[str] = []
        self._rows: tuple[int, Film] | None = None  # the frames the edit changed, as they were (set by the first do)

    def do(self) -> None:
        rows = self.session._put_pose(
            self.frame, self.after, True if self.frame else None, self.after_revision, joints=self.joints
        )
        if self._rows is None:
            self._rows = rows

    def undo(self) -> None:
        self.session._put_pose(self.frame, self.before, self.before_key, self.before_revision, rows=self._rows)

    def merge(self, later: Command) -> bool:
        if (
            self.gesture is None
            or type(later) is not type(self)
            or later.gesture != self.gesture
            or later.frame != self.frame
            or getattr(later, "merge_part", None) != getattr(self, "merge_part", None)
        ):
            return False
        self.after = later.after
        self.after_revision = later.after_revision
        if self.joints is not None:
            self.joints = later.after.changed_joints(self.before)
        self.label = later.label
        self.notes = later.notes
        return True

    def is_noop(self) -> bool:
        return bool(self.after == self.before and (self.frame is None or self.before_key))


class RotateJoint(PoseEdit):
    """ROTATE (Appendix B, Fig. B.6): set one degree of freedom θ, φ or ψ of one joint."""

    def __init__(self, session: Session, joint, dof, value: float, gesture=None, stop_at_limit: bool = False):
        """``stop_at_limit`` (the panel's sliders and boxes): a value outside the limits stops
        at the nearest allowed one along this degree of freedom, the other two held, with a
        note saying so and what is allowed there (``stopped`` holds the details); without it
        the edit is refused (menu commands, scripts)."""
        sk = session.skeleton
        j = session._joint(joint)
        if dof not in DOF_WORDS:
            raise AohmError(f"unknown degree of freedom {dof!r}: expected θ, φ or ψ")
        k = DOF_WORDS[dof]
        value = float(value)
        if not abs(value) <= MAX_ANGLE:  # NaN too; a bigger angle overflows interpolation's sums
            raise AohmError(f"{sk.names[j]}: {DOF_NAMES[k]} = {value:g}° is not a number within ±{MAX_ANGLE:g}°")
        pose = session.pose.copy()
        state = pose.angles[j].copy()
        self.stopped = None
        if stop_at_limit and sk.free[j, k]:
            self.stopped = stop(sk, j, state, k, value)
            if self.stopped is not None:
                value = self.stopped.value
        state[k] = value
        check_state(sk, j, state)  # LimitViolation: refused, nothing changed
        if not sk.free[j, k]:  # within check_state's tolerance of the fixed value: that value
            state[k] = sk.rest_state[j, k]
        pose.angles[j] = state
        if getattr(session, "keep_support", False):
            # posing keeps the body on what held it up: a bent knee brings the body down, not the foot under
            pose = ground(sk, session.pose, pose)
        self.joint, self.dof = j, k
        self.merge_part = (j, k)
        super().__init__(session, pose, f"rotate {sk.names[j]} {DOF_NAMES[k]} to {value:.4g}°", gesture)
        if self.stopped is not None:
            self.notes.append(self.stopped.message)


class TranslateBody(PoseEdit):
    """TRANSLATE (Fig. B.7): move the whole body by (x, y, z) cm, or to ``to``."""

    def __init__(self, session: Session, by=None, to=None, gesture=None):
        if (by is None) == (to is None):
            raise AohmError("translate: give either a displacement or a target position")
        pose = session.pose.copy()
        vec = np.asarray(by if by is not None else to, float).reshape(3)
        if not np.isfinite(vec).all():
            raise AohmError("translate: the coordinates must be numbers")
        with np.errstate(over="ignore", invalid="ignore"):
            root = pose.root + vec if by is not None else vec.copy()
        pose.root = check_place(root, "translate: the body (root)")  # an overflow is refused
        self.merge_part = "root"
        x, y, z = pose.root
        super().__init__(session, pose, f"translate the body to ({x:.4g}, {y:.4g}, {z:.4g})", gesture)


class InitFrame(PoseEdit):
    """INIT-FRAME: the standard initial orientation."""

    def __init__(self, session: Session):
        super().__init__(session, Pose.initial(session.skeleton), "initial orientation")


class PositionJoint(PoseEdit):
    """POSITION: put a joint at a 3-D goal; the reach solver finds the angles (thesis 3.2.1)."""

    def __init__(
        self,
        session: Session,
        joint,
        goal,
        swivel="closest",
        best_effort: bool = False,
        keep=(),
        gesture=None,
        show_swivel: bool = False,
        quick: bool = False,
    ):
        """``show_swivel``: also work out the elbow/knee circle of a hand or foot at the goal
        (thesis Figs. 3.8–3.11) in ``circle``, for a drag to draw; None for other joints or
        an unreachable goal. ``quick``: a drag's live preview (see ``position_joint``).
        The label names where the joint ends up (the goal when it is reached)."""
        sk = session.skeleton
        j = session._joint(joint)
        goal = check_place(np.asarray(goal, float).reshape(3), f"the goal of {sk.names[j]}")
        # posing keeps the body on what held it up (Keep support): the supports on the floor
        # stay where they are when the joint's own solution would move them — unless pins hold
        # joints at this frame: the animator said what stays, and the pins hold it after the
        # pose is put (aohm.interp.pins), the body going where it is dragged
        pinned = session.current is not None and any(
            not p.release and p.first <= session.current <= p.last for p in (session.film.pins or ())
        )
        solve = position_on_supports if getattr(session, "keep_support", False) and not pinned else position_joint
        result = solve(
            sk,
            session.pose,
            sk.names[j],
            goal,
            swivel=swivel,
            best_effort=best_effort,
            keep=keep,
            quick=quick and best_effort,
        )
        self.result = result
        self.goal = goal
        self.joint = j
        self.circle = None
        if show_swivel and limb_of(sk, sk.names[j]) is not None:
            try:
                self.circle = swivel_circle(sk, result.pose, sk.names[j], goal)
            except AohmError:
                pass  # an unreachable goal has no circle; the message says why
        elif show_swivel:  # an imported capture's free limb: its circle, all of it feasible
            self.circle = free_swivel_circle(sk, result.pose, j)
        if result.status != "reached" and not best_effort:
            raise Unreachable(f"{sk.names[j]}: {result.reason or 'the goal cannot be reached'}", result.distance)
        self.merge_part = j
        at = goal if result.status == "reached" else np.asarray(result.achieved, float)
        super().__init__(
            session, result.pose, f"position {sk.names[j]} at ({at[0]:.4g}, {at[1]:.4g}, {at[2]:.4g})", gesture
        )
        if result.status != "reached":
            self.notes.append(
                f"{sk.names[j]}: {result.reason}; it stops at the nearest reachable point, "
                f"{result.distance:.3g} cm from the goal"
            )


class ApplyMenuCommand(PoseEdit):
    """MENU-COM → DO-COM: apply a named menu command to the pose (thesis section 3.3)."""

    def __init__(self, session: Session, name: str, library):
        command = library.get(name)
        result = apply_command(session.skeleton, session.pose, command, library)
        refused = [str(r) for r in result.refused]
        if refused and result.pose == session.pose:  # nothing could be done: a refusal, not an edit
            raise AohmError(f"{command.name} refused: " + "; ".join(refused))
        self.name = command.name
        super().__init__(session, result.pose, f"menu command {command.name}")
        self.notes.extend(f"{command.name}: {r}" for r in refused)
