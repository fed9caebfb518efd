"""The animator's staples in the window: copy / paste / mirror pose (Edit menu),
reach envelope toggles (View menu) and the curve view dock. One call from the main window."""

from __future__ import annotations

from aohm.ui import curves, envelope_menu, pose_actions


def install(window) -> None:
    pose_actions.install(window)
    envelope_menu.install(window)
    curves.install(window)
