"""Menu commands and how they run (thesis sections 3.2.1, 4.1.4 MENU-OPER, Appendix B DO-COM,
CHANGE-PAR).

A :class:`MenuCommand` is a name, a system flag and an ordered list of primitive operations.
CHANGE-PAR never edits the definition: changed values are kept beside the originals (the
thesis's ``mod-val``), applying uses them, ``reset`` drops them.

Operations run strictly in their defined order, because positioning depends on the state
the earlier operations left (thesis 3.2.1: "the different order of the same set of motion
specifications ... may yield different orientations"). A rotation that would leave a joint
limit is refused — "a message is given to the animator that the limit is violated and the
modification is not allowed" (thesis section 2.3) — and the rest of the command still runs;
:class:`ApplyResult` lists every refused step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.errors import AohmError, LimitViolation, UnknownJoint
from aohm.policy import MAX_ANGLE
from aohm.kinematics.fk import forward_pose, named_positions
from aohm.kinematics.positioning import position_joint
from aohm.model.anatomy import set_axis
from aohm.model.limits import wrap_degrees
from aohm.model.pose import Pose, check_state, joint_limit_mask
from aohm.model.skeleton import Skeleton
from aohm.kinematics.support import support_move
from aohm.motion.operations import (
    Call,
    Operation,
    ParameterError,
    Positioning,
    Rotation,
    Support,
    Translation,
    check_angles,
    check_place,
    translated_root,
)

#: Calls nested deeper than this are refused (a guard; the library already refuses cycles).
MAX_CALL_DEPTH = 32


class UnknownCommand(AohmError):
    """A menu-command name the library does not have."""

    def __init__(self, name: str, known=()):
        self.name = name
        hint = f" (known commands: {', '.join(known)})" if known else ""
        super().__init__(f"unknown menu command {name!r}{hint}")


@dataclass
class MenuCommand:
    name: str
    system: bool
    operations: list
    changed: dict = field(default_factory=dict)  # op index (0-based) -> parameters: the mod-val
    line: int | None = None  # where the definition starts, for messages
    op_lines: list = field(default_factory=list)
    description: str = ""  # what it does, in its author's words (the file's comment)

    def __post_init__(self):
        self.name = self.name.upper()
        self.operations = list(self.operations)

    # --- CHANGE-PAR ---------------------------------------------------------------------------
    def change_parameter(self, op_index: int, values) -> None:
        """Keep new ``values`` for operation ``op_index`` (0-based) beside the original."""
        op = self._op(op_index)
        self.changed[op_index] = op.with_parameters(values).parameters

    def reset(self, op_index: int | None = None) -> None:
        """Forget the changed values of one operation, or of all of them."""
        if op_index is None:
            self.changed.clear()
        else:
            self._op(op_index)
            self.changed.pop(op_index, None)

    def _op(self, i: int) -> Operation:
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < len(self.operations):
            raise ParameterError(
                f"{self.name} has operations 1 to {len(self.operations)}; "
                f"there is no operation {i + 1 if isinstance(i, int) else i!r}"
            )
        return self.operations[i]

    @property
    def is_changed(self) -> bool:
        return bool(self.changed)

    @property
    def effective(self) -> list:
        """The operations as they run: the changed values where there are some."""
        return [
            op.with_parameters(self.changed[i]) if i in self.changed else op for i, op in enumerate(self.operations)
        ]

    @property
    def calls(self) -> list[str]:
        return [op.command.upper() for op in self.operations if isinstance(op, Call)]

    def copy(self, *, name: str | None = None, system: bool | None = None) -> "MenuCommand":
        return MenuCommand(
            name or self.name,
            self.system if system is None else system,
            list(self.operations),
            dict(self.changed),
            self.line,
            list(self.op_lines),
            self.description,
        )

    def summary(self) -> str:
        """What the command does, for DO-COM's list: its description, or (a command recorded
        by DEFINE-COM has none) what its operations touch: "rotates RHIP, RKNEE; moves the body"."""
        if self.description:
            return self.description
        rotated, positioned, calls, moved = [], [], [], False
        for op in self.operations:
            if op.kind == "rotate" and op.joint not in rotated:
                rotated.append(op.joint)
            elif op.kind == "position" and op.joint not in positioned:
                positioned.append(op.joint)
            elif op.kind == "call" and op.command.upper() not in calls:
                calls.append(op.command.upper())
            elif op.kind == "translate":
                moved = True
        parts = []
        if rotated:
            parts.append("rotates " + _listed(rotated))
        if positioned:
            parts.append("positions " + _listed(positioned))
        if moved:
            parts.append("moves the body")
        if calls:
            parts.append("runs " + _listed(calls))
        return "; ".join(parts) or "does nothing"


def _listed(names: list[str], most: int = 6) -> str:
    shown = ", ".join(names[:most])
    return shown + (f" and {len(names) - most} more" if len(names) > most else "")


@dataclass
class ApplyResult:
    pose: Pose  # a new pose; the input is never changed
    refused: list = field(default_factory=list)  # one message per refused step

    @property
    def ok(self) -> bool:
        return not self.refused


def rotated_state(skeleton: Skeleton, joint: int, state, op: Rotation) -> np.ndarray:
    """The joint state ``op`` asks for (not yet checked against the limits)."""
    if op.anatomical:
        try:
            return set_axis(skeleton, joint, state, str(op.axis), op.angle, relative=op.relative)
        except ValueError as e:  # a figure whose joint has no such axis (another figure)
            raise ParameterError(str(e)) from None
    new = np.array(state, float)
    k = int(op.axis) - 1
    new[k] = new[k] + op.angle if op.relative else op.angle
    if not skeleton.flexion[joint] and skeleton.free[joint, 1]:
        # A spherical joint's θ < 0 is the same swing as (-θ, φ + 180°) (S(-θ, φ, ψ) =
        # S(θ, φ + π, ψ)), and the limit tests read either form. It is kept as written, as the
        # editor's slider keeps it: rewriting it would turn the next relative θ step the other
        # way ("θ by -0.25" then "θ by +0.25" must come back to where it started).
        if not -180.0 <= new[1] <= 180.0:  # keep ±180 as written (the rest state has 180)
            new[1] = float(wrap_degrees(new[1]))
    return new


def apply_operation(skeleton: Skeleton, pose: Pose, op: Operation, library=None, *, _stack=()) -> ApplyResult:
    """Run one primitive operation on a copy of ``pose`` (a support alone: the pose put on the
    floor on the named joints, those already on it kept where they are)."""
    start = pose
    pose = pose.copy()
    refused: list[str] = []
    _run(skeleton, pose, op, library, refused, _stack, "", start)
    return ApplyResult(pose, refused)


def apply_command(skeleton: Skeleton, pose: Pose, command: MenuCommand, library=None) -> ApplyResult:
    """DO-COM: run the command's (changed) operations in order on a copy of ``pose``."""
    pose = pose.copy()
    refused: list[str] = []
    if library is not None and command.calls:  # a library built by hand was never checked
        from aohm.motion.library import call_budget_problem  # here: the library imports this module

        problem = call_budget_problem(command, library)
        if problem:
            return ApplyResult(pose, [f"{problem}; the command is not run"])
    _run_command(skeleton, pose, command, library, refused, ())
    return ApplyResult(pose, refused)


def _run_command(skeleton, pose, command, library, refused, stack) -> None:
    if command.name in stack:
        refused.append(f"{command.name}: calls itself ({' → '.join([*stack, command.name])}); the call is not run")
        return
    if len(stack) >= MAX_CALL_DEPTH:
        refused.append(f"{command.name}: calls are nested more than {MAX_CALL_DEPTH} deep; the call is not run")
        return
    stack = (*stack, command.name)
    start = pose.copy()  # a support keeps on the floor what was on it when the command started
    ops = command.effective
    i = 0
    while i < len(ops):
        op = ops[i]
        if isinstance(op, Rotation):
            # consecutive rotations of one joint are one change of its state: (θ, φ) name one
            # direction together, and setting them one at a time would pass through directions
            # nobody asked for (and refuse a reachable goal on the way)
            k = i + 1
            while k < len(ops) and isinstance(ops[k], Rotation) and ops[k].joint == op.joint:
                k += 1
            steps = f"step {i + 1}" if k == i + 1 else f"steps {i + 1}–{k}"
            what = "; ".join(o.describe() for o in ops[i:k])
            _rotate(skeleton, pose, ops[i:k], refused, f"{command.name} {steps} ({what}): ")
            i = k
            continue
        _run(skeleton, pose, op, library, refused, stack, f"{command.name} step {i + 1} ({op.describe()}): ", start)
        i += 1


def _rotate(skeleton, pose, ops, refused, where) -> None:
    """Rotations of one joint: the resulting state is checked once, and refused as a whole.
    A joint the figure does not have (a library meeting another figure) refuses the step."""
    try:
        j = skeleton.joint_index(ops[0].joint)
    except UnknownJoint as e:
        refused.append(f"{where}{e}; the modification is not done")
        return
    new = pose.angles[j]
    big = [op.angle for op in ops if not abs(op.angle) <= MAX_ANGLE]
    if big:
        refused.append(
            f"{where}{skeleton.names[j]}: an angle of {big[0]:g}° is beyond ±{MAX_ANGLE:g}°, more "
            "than a joint may hold; the modification is not allowed"
        )
        return
    try:
        # the angles given and the state met are within ±MAX_ANGLE, so their sums cannot overflow
        check_angles(skeleton.names[j], new)
        for op in ops:
            new = rotated_state(skeleton, j, new, op)
        check_angles(skeleton.names[j], new)
    except ParameterError as e:  # refused like a limit
        refused.append(f"{where}{e}; the modification is not allowed")
        return
    problem = limit_problem(skeleton, j, new)
    if problem is not None:
        refused.append(f"{where}{problem}; the modification is not allowed")
        return
    pose.angles[j] = new


def limit_problem(skeleton: Skeleton, joint: int, state) -> LimitViolation | None:
    """None if ``state`` is one the joint may take, else the violation to report.

    The core's limit test decides; check_state supplies the thesis-style message.
    """
    if joint_limit_mask(skeleton, joint, np.asarray(state, float)[None])[0]:
        return None
    try:
        check_state(skeleton, joint, state)
    except LimitViolation as e:
        return e
    lim = skeleton.limits[joint]
    return LimitViolation(skeleton.names[joint], "(θ, φ)", float(state[0]), f"{lim.polygon} [at φ = {state[1]:.4g}°]")


def _run(skeleton, pose, op, library, refused, stack, where, start=None) -> None:
    """Run ``op`` on ``pose`` in place; a refusal appends its message and leaves ``pose`` as it was.
    ``start``: the pose the running command began with (what a support keeps on the floor)."""
    if isinstance(op, Rotation):
        _rotate(skeleton, pose, [op], refused, where)
    elif isinstance(op, Translation):
        try:
            pose.root = translated_root(pose.root, op)
        except ParameterError as e:
            refused.append(f"{where}{e}; the translation is not done")
    elif isinstance(op, Positioning):
        _position(skeleton, pose, op, refused, where)
    elif isinstance(op, Support):
        try:
            move = support_move(skeleton, pose if start is None else start, pose, op.joints)
            pose.root = check_place(np.asarray(pose.root, float) + move, "the body (root)")
        except AohmError as e:  # a joint the figure lacks (a library meeting another figure)
            refused.append(f"{where}{e}; the body is not placed")
    elif isinstance(op, Call):
        if library is None:
            refused.append(f"{where}no command library to look {op.command} up in; the call is not run")
            return
        try:
            called = library.get(op.command)
        except UnknownCommand as e:
            refused.append(f"{where}{e}; the call is not run")
            return
        _run_command(skeleton, pose, called, library, refused, stack)
    else:
        raise TypeError(f"not a primitive operation: {op!r}")


def positioning_goal(skeleton: Skeleton, pose: Pose, op: Positioning) -> np.ndarray:
    """World goal of a positioning step: as given, or relative to the joint's current place."""
    if not op.relative:
        return check_place(op.vector, f"the goal of {op.joint}")
    where = named_positions(skeleton, forward_pose(skeleton, pose))
    if op.joint not in where:
        skeleton.joint_index(op.joint)  # raises UnknownJoint with the figure's names
    with np.errstate(over="ignore", invalid="ignore"):
        return check_place(where[op.joint] + op.vector, f"the goal of {op.joint}")


def _position(skeleton, pose, op, refused, where) -> None:
    try:
        goal = positioning_goal(skeleton, pose, op)  # an unknown joint is refused like any other goal
        result = position_joint(skeleton, pose, op.joint, goal)
    except AohmError as e:  # UnknownJoint, Unreachable, LimitViolation, a bad goal
        refused.append(f"{where}{e}; the positioning is not done")
        return
    if result.status != "reached":
        reason = result.reason or "unreachable"
        refused.append(
            f"{where}{op.joint} cannot reach ({goal[0]:.4g}, {goal[1]:.4g}, {goal[2]:.4g}): {reason}; "
            "the positioning is not done"
        )
        return
    pose.root = np.array(result.pose.root, float)
    pose.angles = np.array(result.pose.angles, float)
