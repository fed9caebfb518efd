"""The animator's staples in the window: copy / paste / mirror pose (Edit menu),
reach envelope toggles (View menu), the curve editor and the dope sheet (tabs of one bottom
dock strip that grows the window rather than the 3-D views giving way). One call from the main
window."""

from __future__ import annotations

from aohm.ui import curves, dope_sheet, envelope_menu, pose_actions
from aohm.ui.docks import keep_views_size


def install(window) -> None:
    pose_actions.install(window)
    envelope_menu.install(window)
    curve_dock = curves.install(window)
    dope_dock = dope_sheet.install(window)
    window.tabifyDockWidget(curve_dock, dope_dock)
    keep_views_size(window, (curve_dock, dope_dock))
