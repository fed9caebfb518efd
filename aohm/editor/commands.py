"""Every edit as a command with do()/undo() and a label (docs/design.md section 2; glue's
core/command.py pattern): the editor's commands under one name, from the modules that hold
them by concept (``command``: what a command is, gestures, the merge, :class:`History`;
``film_edit``: the film edit's undo; ``pose_edits``, ``frame_edits``, ``film_edits``). The UI
wraps them in QUndoCommands; scripts and tests use :class:`History` directly.

What every command promises (made or refused before anything changes; gestures that merge)
is said in ``aohm.editor.command``.
"""

from __future__ import annotations

from aohm.editor.command import new_gesture, Command, merge_steps, History
from aohm.editor.film_edit import FilmEdit
from aohm.editor.pose_edits import (
    DOF_WORDS,
    PoseEdit,
    RotateJoint,
    TranslateBody,
    InitFrame,
    PositionJoint,
    ApplyMenuCommand,
)
from aohm.editor.frame_edits import (
    SaveFrame,
    InsertFrame,
    CopyFrame,
    DeleteFrames,
    SetKey,
    KeyJoints,
    SetFrameRate,
    CopyFrames,
    RetimeKeys,
)
from aohm.editor.film_edits import (
    Interpolate,
    Bake,
    standing_pose,
    InitFilm,
    ReplaceFilm,
    LoadFilm,
    Walk,
    walk_step,
    InterpolateRange,
    PLACES,
    same_figure,
    PlaceFilm,
)

__all__ = [
    "DOF_WORDS",
    "new_gesture",
    "Command",
    "merge_steps",
    "PoseEdit",
    "RotateJoint",
    "TranslateBody",
    "InitFrame",
    "PositionJoint",
    "ApplyMenuCommand",
    "FilmEdit",
    "SaveFrame",
    "InsertFrame",
    "CopyFrame",
    "DeleteFrames",
    "SetKey",
    "Interpolate",
    "Bake",
    "KeyJoints",
    "SetFrameRate",
    "standing_pose",
    "InitFilm",
    "ReplaceFilm",
    "LoadFilm",
    "Walk",
    "walk_step",
    "InterpolateRange",
    "CopyFrames",
    "PLACES",
    "same_figure",
    "PlaceFilm",
    "RetimeKeys",
    "History",
]
