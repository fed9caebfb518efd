"""Errors a person can cause. Each one is shown as a message, never as a traceback.

The CLI maps them to exit codes (docs/design.md section 4): input and argument problems exit 2,
"asked for something impossible" (an unreachable goal) exits 3.
"""

from __future__ import annotations


class AohmError(Exception):
    """Base of every error the user can cause; ``str()`` is the message to show."""

    exit_code = 2


class FormatError(AohmError):
    """A file that does not follow its documented format (docs/formats.md)."""

    #: The menu command whose definition this error broke, when it is one (aohm.io.mcom).
    command: str | None = None

    def __init__(self, path, line: int | None, message: str):
        self.path = str(path)
        self.line = line
        self.message = message
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")


class FrameNumberError(AohmError):
    """A frame number outside the film. Numbers in messages are 1-based, as people count."""


class UnknownJoint(AohmError):
    """A joint name the figure does not have."""

    def __init__(self, name: str, known=()):
        self.name = name
        hint = f" (the figure has {', '.join(known)})" if known else ""
        super().__init__(f"unknown joint {name!r}{hint}")


class LimitViolation(AohmError):
    """A joint state that would leave the joint's limits (thesis section 2.3; refused, not stored)."""

    def __init__(self, joint: str, dof: str, value: float, limit: str):
        self.joint = joint
        self.dof = dof
        self.value = value
        self.limit = limit
        super().__init__(f"{joint}: {dof} = {value:.4g}° is outside the joint limit {limit}")


class Unreachable(AohmError):
    """A goal the figure cannot reach; ``reason`` says why (too far, flexion limit, ...)."""

    exit_code = 3

    def __init__(self, reason: str, distance: float | None = None):
        self.reason = reason
        self.distance = distance
        super().__init__(reason)
