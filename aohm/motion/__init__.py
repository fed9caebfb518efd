"""Semi goal-directed and goal-directed animation (thesis sections 3.2.1, 4.1.4, Appendix B).

* primitive operations R / T / P / call, relative or absolute, and support — :mod:`aohm.motion.operations`
* menu commands, CHANGE-PAR (mod-val), DO-COM — :mod:`aohm.motion.command`
* the library of system and user commands and its m-com files — :mod:`aohm.motion.library`,
  :mod:`aohm.io.mcom` (the file format)
* DEFINE-COM — :mod:`aohm.motion.recorder`
* the goal-directed WALK — :mod:`aohm.motion.walk`
"""

from aohm.motion.command import ApplyResult, MenuCommand, UnknownCommand, apply_command, apply_operation
from aohm.motion.library import CommandRefused, Library, default_user_path, load_library
from aohm.motion.operations import Call, Positioning, Rotation, Support, Translation
from aohm.motion.recorder import Recorder, RecordingError

__all__ = [
    "ApplyResult",
    "Call",
    "CommandRefused",
    "Library",
    "MenuCommand",
    "Positioning",
    "Recorder",
    "RecordingError",
    "Rotation",
    "Support",
    "Translation",
    "UnknownCommand",
    "apply_command",
    "apply_operation",
    "default_user_path",
    "load_library",
]
