"""The animator's staples in the window (issue 15): reach envelope toggles (View menu), copy /
paste / mirror pose (Edit menu) and the curve view dock. One call from the main window."""

from __future__ import annotations


def install(window) -> None:
    from aohm.ui import envelope_menu

    envelope_menu.install(window)
