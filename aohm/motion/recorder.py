"""DEFINE-COM: record what the animator does as a new menu command (thesis Appendix B, Fig. B.10;
section 4.1.4: "a global flag set whenever user is defining a menu command and each of the
primitive operation is added to a temporary list ... until the user tells that he is done").

While recording, every operation the animator performs at any level — a rotation, a
translation, a positioning, another menu command — is captured. The relative/absolute switch
says how each step is written down:

* relative — as a change: "θ by +20", "move by (0, -5, 0)", "the wrist 10 cm higher";
* absolute — as a result: "θ to 35", "root to (0, 95, 0)", "the wrist to (x, y, z)".

The editor either hands over the operation it ran together with the pose it ran on
(:meth:`Recorder.record`), or lets the recorder run it (:meth:`Recorder.perform`). A step that
was refused is not recorded. DONE names the command, CANCEL drops it.
"""

from __future__ import annotations

import numpy as np

from aohm.errors import AohmError
from aohm.io.mcom import valid_name
from aohm.model.anatomy import anatomical, reading
from aohm.model.pose import Pose
from aohm.model.skeleton import Skeleton
from aohm.motion.command import ApplyResult, MenuCommand, apply_operation, positioning_goal
from aohm.motion.operations import Call, Positioning, Rotation, Support, Translation


class RecordingError(AohmError):
    """DEFINE-COM used out of order (DONE without START, an empty recording, a bad name)."""


class Recorder:
    def __init__(self, skeleton: Skeleton | None = None, relative: bool = True):
        self.skeleton = skeleton
        self.relative = relative
        self.recording = False
        self._ops: list = []

    @property
    def operations(self) -> list:
        return list(self._ops)

    def start(self) -> None:
        self.recording = True
        self._ops = []

    def set_relative(self, relative: bool) -> None:
        """The thesis's "operation nature switching mechanism" (Fig. B.10); applies to what follows."""
        self.relative = bool(relative)

    def record(self, operation, before: Pose | None = None) -> None:
        """Capture an operation the animator ran on pose ``before``.

        ``before`` is needed only when the operation must be rewritten in the other mode
        (an absolute slider setting recorded as a relative change, or the reverse).
        """
        if not self.recording:
            return
        self._ops.append(self._in_mode(operation, before))

    def perform(self, pose: Pose, operation, library=None) -> ApplyResult:
        """Run ``operation`` on ``pose`` and record it unless it was refused."""
        if self.skeleton is None:
            raise RecordingError("the recorder needs the figure to perform operations")
        result = apply_operation(self.skeleton, pose, operation, library)
        if not result.refused:
            self.record(operation, pose)
        return result

    def done(self, name: str) -> MenuCommand:
        if not self.recording:
            raise RecordingError("DONE without DEFINE-COM: nothing is being recorded")
        if not self._ops:
            raise RecordingError("nothing was recorded: do some operations before DONE, or CANCEL")
        if not valid_name(str(name)):
            raise RecordingError(f"{name!r} is not a command name: use letters, digits and - _ . +")
        cmd = MenuCommand(str(name), False, self._ops)
        self.recording = False
        self._ops = []
        return cmd

    def cancel(self) -> None:
        self.recording = False
        self._ops = []

    # --- relative <-> absolute ------------------------------------------------------------
    def _in_mode(self, op, before):
        if isinstance(op, (Call, Support)) or op.relative == self.relative:
            return op
        if before is None:
            raise RecordingError(
                f"to record '{op.describe()}' as {'relative' if self.relative else 'absolute'}, "
                "the pose it was applied to is needed"
            )
        sk = self.skeleton
        if sk is None:
            raise RecordingError("the recorder needs the figure to rewrite operations between relative and absolute")
        if isinstance(op, Translation):
            after = before.root + op.vector if op.relative else op.vector
            v = [exact_change(a, b) for a, b in zip(before.root, after)] if self.relative else after
            x, y, z = map(float, v)
            return Translation(x, y, z, relative=self.relative)
        if isinstance(op, Positioning):
            goal = positioning_goal(sk, before, op)
            if self.relative:
                now = positioning_goal(sk, before, Positioning(op.joint, 0.0, 0.0, 0.0, relative=True))
                goal = np.array([exact_change(a, b) for a, b in zip(now, goal)])
            x, y, z = map(float, goal)
            return Positioning(op.joint, x, y, z, relative=self.relative)
        if isinstance(op, Rotation):
            j = sk.joint_index(op.joint)
            if op.anatomical:  # the axis's anatomical value, the joint's others held as they are
                current = float(anatomical(sk, j, before.angles[j])[reading(sk, j).words.index(str(op.axis))])
            else:
                current = float(before.angles[j, int(op.axis) - 1])
            target = current + op.angle if op.relative else op.angle
            value = exact_change(current, target) if self.relative else target
            return Rotation(op.joint, op.axis, float(value), relative=self.relative)
        raise TypeError(f"not a primitive operation: {op!r}")


def exact_change(current: float, target: float) -> float:
    """A change d with current + d == target exactly in floating point, where one exists nearby.

    target − current rounds, so adding it back can miss target by an ulp; the neighbours of the
    rounded difference are tried, so a relative recording replays bit for bit on its pose.
    """
    current, target = float(current), float(target)
    d = target - current
    if current + d == target:
        return d
    for direction in (np.inf, -np.inf):
        e = d
        for _ in range(4):
            e = float(np.nextafter(e, direction))
            if current + e == target:
                return e
    return d


def record_pose_change(recorder: Recorder, before: Pose, after: Pose) -> None:
    """Record a free-form edit (a drag, a slider gesture) as the rotations and translation that
    turn ``before`` into ``after``, one step per changed value, in joint order."""
    sk = recorder.skeleton
    if not np.array_equal(before.root, after.root):
        x, y, z = map(float, after.root)
        recorder.record(Translation(x, y, z, relative=False), before)
    for j, k in zip(*np.nonzero(before.angles != after.angles)):
        if sk is None:
            raise RecordingError("the recorder needs the figure to record joint rotations")
        recorder.record(Rotation(sk.names[j], int(k) + 1, float(after.angles[j, k]), relative=False), before)
