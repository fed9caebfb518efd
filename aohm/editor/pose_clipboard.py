"""Copy / paste pose: the whole pose or the selected joints, between frames and
between films of the same figure, and "paste flipped" (the mirror image, ``aohm.model.mirror``).

The clipboard carries a pose as text in the film's own syntax — a one-frame film written and
read by ``aohm.io.film`` (so it names or embeds its figure and can be saved as a .film) — with
one comment line that says which joints were copied:

    # pose-joints RSHOULDER RELBOW RWRIST        ('all' for the whole pose, body position too)

Pasting respects limits: a state outside the target joint's limits is refused with its
message, the rest is applied. Text that is not a pose, or a pose of another figure, is refused
with a one-line message and nothing changes.
"""

from __future__ import annotations

import re

import numpy as np

from aohm.editor.commands import PoseEdit
from aohm.editor.session import Session
from aohm.errors import AohmError, FormatError
from aohm.io.figure_writer import figure_text
from aohm.io.film import FILM_MAGIC, film_text, parse_film
from aohm.io.film_figure import nameable
from aohm.model.film import Film
from aohm.model.mirror import mirror_pose, symmetry_of
from aohm.model.pose import Pose, check_state
from aohm.model.skeleton import Skeleton

MARK = "# pose-joints"
_MARK_LINE = re.compile(r"^\s*# pose-joints\b(.*)$", re.M)


class ClipboardError(AohmError):
    """Clipboard text that is not a pose of this figure."""


def copied_joints(skeleton: Skeleton, selected: int | None) -> list[int] | None:
    """What a copy takes: the selected joint and every joint below it (the limb hanging from a
    shoulder, a hip ...), or None — the whole pose — with no joint or the root selected."""
    if selected is None or skeleton.parents[selected] < 0:
        return None
    out = [int(selected)]
    k = 0
    while k < len(out):
        out.extend(skeleton.children[out[k]])
        k += 1
    return sorted(out)


def pose_text(film: Film, pose: Pose, joints=None) -> str:
    """The clipboard text of ``pose`` (joints: indices, or None for the whole pose)."""
    sk = film.skeleton
    one = Film.single(sk, pose, fps=film.fps, figure=film.figure)
    embed = None
    if film.figure not in ("default",) and not nameable(film.figure):
        embed = figure_text(sk)
    text = film_text(one, embed=embed)
    names = "all" if joints is None else " ".join(sk.names[j] for j in joints)
    return f"{text}{MARK} {names}\n"


def read_pose_text(text: str, skeleton: Skeleton) -> tuple[Pose, list[int] | None]:
    """(pose, joints or None for the whole pose) from clipboard text, for this figure."""
    if not isinstance(text, str) or FILM_MAGIC not in text:
        raise ClipboardError("the clipboard holds no pose (copy one with Copy pose, or a one-frame .film)")
    try:
        film = parse_film(text, "clipboard")
    except FormatError as e:
        raise ClipboardError(f"the clipboard holds no pose: {e.message} (line {e.line})") from None
    if len(film) != 1:
        raise ClipboardError(f"the clipboard holds a film of {len(film)} frames, not one pose")
    other = film.skeleton
    if other is not skeleton and (
        other.names != skeleton.names
        or not np.array_equal(other.parents, skeleton.parents)
        or other.motions != skeleton.motions
    ):
        raise ClipboardError(
            "the clipboard pose is for another figure "
            f"({len(other)} joints from {other.root}; this film's figure has {len(skeleton)} "
            f"from {skeleton.root})"
        )
    m = _MARK_LINE.search(text)
    words = m.group(1).split() if m else ["all"]
    if words == ["all"]:
        joints = None
    else:
        unknown = [w for w in words if w not in skeleton.index]
        if unknown or not words:
            raise ClipboardError(
                f"the clipboard's pose-joints line names joints this figure lacks: {' '.join(unknown)}"
            )
        joints = sorted(skeleton.index[w] for w in words)
    return film.load_frame(1), joints


class PastePose(PoseEdit):
    """Paste (or paste flipped) the clipboard's pose onto the frame under consideration."""

    def __init__(self, session: Session, text: str, flipped: bool = False):
        sk = session.skeleton
        pose, joints = read_pose_text(text, sk)
        if flipped:
            pose = mirror_pose(sk, pose, "both")  # MirrorError for a figure without pairs
            if joints is not None:
                joints = sorted(int(symmetry_of(sk).partner[j]) for j in joints)
        after = session.pose.copy()
        targets = range(len(sk)) if joints is None else joints
        refused = []
        applied = []
        for j in targets:
            try:
                check_state(sk, j, pose.angles[j])
            except AohmError as e:
                refused.append(str(e))
                continue
            after.angles[j] = pose.angles[j]
            applied.append(j)
        if not applied:
            raise AohmError("paste refused: " + "; ".join(refused))
        if joints is None:
            after.root = pose.root.copy()
        what = "pose" if joints is None else (sk.names[joints[0]] + (" and below" if len(joints) > 1 else ""))
        super().__init__(session, after, f"paste {'flipped ' if flipped else ''}{what}")
        self.notes.extend(f"not pasted: {r}" for r in refused)


class MirrorPose(PoseEdit):
    """Mirror the pose left ↔ right (``both``) or one side onto the other (``left``: the left
    side's mirror image onto the right)."""

    def __init__(self, session: Session, side: str = "both"):
        after = mirror_pose(session.skeleton, session.pose, side)
        label = {
            "both": "mirror pose",
            "left": "mirror left side onto right",
            "right": "mirror right side onto left",
        }.get(side, f"mirror {side}")
        super().__init__(session, after, label)
