"""Edit → Copy pose (Ctrl+C), Paste pose (Ctrl+V), Paste flipped (Ctrl+Shift+V) and the mirror
commands (Ctrl+M both ways; one side onto the other). The system clipboard carries
the pose as film text (``aohm.editor.pose_clipboard``), so a pose copied in one window pastes
into another film of the same figure, or into a text editor."""

from __future__ import annotations

from PySide6.QtGui import QGuiApplication

from aohm.editor.pose_clipboard import MirrorPose, PastePose, copied_joints, pose_text
from aohm.editor.selection_edits import MirrorJoints


class PoseActions:
    def __init__(self, window):
        self.window = window
        A = window._act
        acts = [
            A(
                "copy_pose",
                "Copy pose",
                self.copy,
                "Ctrl+C",
                tip="copy the pose (the selected joint and the joints below it, when one is selected)",
            ),
            A(
                "paste_pose",
                "Paste pose",
                lambda: self.paste(False),
                "Ctrl+V",
                tip="paste the copied pose onto this frame (states outside a joint's limits are refused)",
            ),
            A(
                "paste_flipped",
                "Paste flipped",
                lambda: self.paste(True),
                "Ctrl+Shift+V",
                tip="paste the mirror image of the copied pose (left ↔ right)",
            ),
            None,
            A(
                "mirror_pose",
                "Mirror pose",
                lambda: self.mirror("both"),
                "Ctrl+M",
                tip="mirror the pose left ↔ right through the figure's symmetry plane",
            ),
            A(
                "mirror_left",
                "Mirror left side onto right",
                lambda: self.mirror("left"),
                tip="the right side takes the mirror image of the left side",
            ),
            A(
                "mirror_right",
                "Mirror right side onto left",
                lambda: self.mirror("right"),
                tip="the left side takes the mirror image of the right side",
            ),
            A(
                "mirror_selection",
                "Mirror selected joints",
                self.mirror_selection,
                "Ctrl+Shift+M",
                tip="each selected joint takes the mirror image of its partner's state (left ↔ right)",
            ),
        ]
        menu = window.edit_menu
        menu.addSeparator()
        for a in acts:
            if a is None:
                menu.addSeparator()
            else:
                menu.addAction(a)
                window.addAction(a)  # the shortcuts work wherever the focus is in the window

    def copy(self) -> str:
        """Copy the pose: the selected joint and the joints below it; with several joints
        selected (Shift-click, box select), exactly those."""
        s = self.window.session
        if len(s.selection) > 1:
            joints = sorted(s.selection)
            QGuiApplication.clipboard().setText(pose_text(s.film, s.pose, joints))
            self.window.say(f"copied {len(joints)} joints: " + ", ".join(s.skeleton.names[j] for j in joints))
            return pose_text(s.film, s.pose, joints)
        joints = copied_joints(s.skeleton, s.selected)
        text = pose_text(s.film, s.pose, joints)
        QGuiApplication.clipboard().setText(text)
        what = "the pose" if joints is None else f"{s.skeleton.names[joints[0]]} and {len(joints) - 1} joints below"
        self.window.say(
            f"copied {what}" if joints is None or len(joints) > 1 else f"copied {s.skeleton.names[joints[0]]}"
        )
        return text

    def paste(self, flipped: bool):
        text = QGuiApplication.clipboard().text()
        return self.window.push(lambda: PastePose(self.window.session, text, flipped))

    def mirror(self, side: str):
        return self.window.push(lambda: MirrorPose(self.window.session, side))

    def mirror_selection(self):
        s = self.window.session
        if not s.selection:
            return self.window.say("select the joints to mirror first (click, Shift-click, Shift-drag)", "warning")
        return self.window.push(lambda: MirrorJoints(s, s.selection))


def install(window) -> PoseActions:
    window.pose_actions = PoseActions(window)
    return window.pose_actions
