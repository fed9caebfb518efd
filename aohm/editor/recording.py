"""DEFINE-COM in the editor (thesis Appendix B, Fig. B.10): the editor commands the animator
runs while recording become the primitive operations of a new menu command.

:class:`aohm.motion.Recorder` keeps the operations and writes each one relative or absolute;
this module says which operation an editor command is, and holds back a gesture (one slider
drag, one joint drag: many commands merged into one undo step) until it ends, so it is
recorded once, from the pose before it to its last state. DONE names the command and saves
it with the animator's file; when that fails, nothing is lost and the recording goes on.
"""

from __future__ import annotations

from pathlib import Path

from aohm.editor.anatomical_edit import RotateAnatomical
from aohm.editor import commands as C
from aohm.editor.menu_library import UserFileNotWritten, add_user_command
from aohm.errors import AohmError
from aohm.motion.command import MenuCommand
from aohm.motion.operations import Call, Positioning, Rotation, Translation
from aohm.motion.recorder import Recorder, RecordingError, record_pose_change


class CommandRecording:
    """One DEFINE-COM, from its start to DONE or CANCEL."""

    def __init__(self, skeleton, relative: bool = True):
        self.skeleton = skeleton
        self.recorder = Recorder(skeleton, relative=relative)
        self.recorder.start()
        self._pending = None  # (the pose before the gesture, its latest command)

    @property
    def recording(self) -> bool:
        return self.recorder.recording

    @property
    def operations(self) -> list:
        """The operations recorded so far (a gesture still going on not among them)."""
        return self.recorder.operations

    @property
    def count(self) -> int:
        """Operations recorded, a gesture still going on counted as one."""
        return len(self.recorder.operations) + (1 if self._pending is not None else 0)

    def set_relative(self, relative: bool) -> None:
        """Relative (changes) or absolute (results), for what is recorded from now on."""
        self.recorder.set_relative(relative)

    def record(self, command: C.PoseEdit) -> None:
        """A pose edit the editor ran; a gesture is recorded once, when another command comes
        or DONE flushes it."""
        pending = self._pending
        if pending is not None and (command.gesture is None or command.gesture != pending[1].gesture):
            self.flush()
            pending = None
        if command.gesture is not None:
            first = pending[0] if pending is not None else command.before
            self._pending = (first, command)
        else:
            self._record_now(command, command.before)

    def flush(self) -> None:
        """Record the gesture going on, if any."""
        pending, self._pending = self._pending, None
        if pending is not None:
            self._record_now(pending[1], pending[0])

    def ready(self) -> None:
        """Before DONE asks for a name: the gesture recorded, and something there to name."""
        self.flush()
        if not self.recorder.operations:
            raise RecordingError("nothing was recorded: do some operations before DONE, or CANCEL")

    def done(self, name: str, library) -> tuple[MenuCommand, Path]:
        """DONE: the new command ``name`` in ``library`` and in the animator's file; (it, the
        file). Refused or not saved, the library is as before and the recording goes on with
        what it had, so DONE can be tried again (with a better name)."""
        self.ready()
        command = self.recorder.done(name)  # a bad name raises here, still recording
        try:
            path = add_user_command(library, command)
        except UserFileNotWritten as e:
            self._resume(command)
            raise UserFileNotWritten(f"{e}; still recording (DONE tries again)") from None
        except AohmError:  # refused by the library (a system name, a call cycle, ...)
            self._resume(command)
            raise
        return command, path

    def cancel(self) -> None:
        """CANCEL: nothing recorded."""
        self._pending = None
        self.recorder.cancel()

    def _resume(self, command: MenuCommand) -> None:
        """Go on recording with the operations of ``command`` already there, each kept as it
        was written (the switch may have changed since: an operation is not rewritten without
        its pose), and the switch as it is."""
        relative = self.recorder.relative
        self.recorder.start()
        for op in command.operations:
            self.recorder.set_relative(getattr(op, "relative", relative))
            self.recorder.record(op)
        self.recorder.set_relative(relative)

    def _record_now(self, command, before) -> None:
        rec, sk = self.recorder, self.skeleton
        if isinstance(command, C.RotateJoint):
            rec.record(
                Rotation(
                    sk.names[command.joint],
                    command.dof + 1,
                    float(command.after.angles[command.joint, command.dof]),
                    relative=False,
                ),
                before,
            )
        elif isinstance(command, RotateAnatomical):  # kept in the animator's terms: 'rotate LHIP flexion to 30'
            rec.record(Rotation(sk.names[command.joint], command.word, float(command.value), relative=False), before)
        elif isinstance(command, C.TranslateBody):
            x, y, z = map(float, command.after.root)
            rec.record(Translation(x, y, z, relative=False), before)
        elif isinstance(command, C.PositionJoint) and command.result.status == "reached":
            x, y, z = map(float, command.goal)
            rec.record(Positioning(sk.names[command.joint], x, y, z, relative=False), before)
        elif isinstance(command, C.ApplyMenuCommand):
            rec.record(Call(command.name))
        else:
            record_pose_change(rec, before, command.after)
