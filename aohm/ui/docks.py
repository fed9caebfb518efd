"""A dock the window shows on demand: placed, hidden until asked for, and toggled by an action
in one of the menus (the curve view, the Layers panel). Written once so that every such dock is
found, sized and named the same way."""

from __future__ import annotations


def install_dock(
    window, dock, area, orientation, size: int, text: str, shortcut: str, tip: str, menu: str, action: str
):
    """Add ``dock`` at ``area`` (``size`` px across ``orientation``), hidden, with its toggle
    action as ``window.actions[action]`` at the end of the menu titled ``menu``."""
    window.addDockWidget(area, dock)
    window.resizeDocks([dock], [size], orientation)
    dock.hide()
    toggle = dock.toggleViewAction()
    toggle.setText(text)
    toggle.setShortcut(shortcut)
    toggle.setToolTip(tip)
    window.actions[action] = toggle
    for a in window.menuBar().actions():
        if a.text().replace("&", "") == menu:
            a.menu().addSeparator()
            a.menu().addAction(toggle)
    return dock


def keep_views_size(window, docks) -> None:
    """The bottom docks (the curve editor, the dope sheet: tabs of one strip) take their room
    from a taller window, not from the 3-D views: showing the first of them grows the window
    downwards by the strip's height as far as the screen allows, and hiding the last gives that
    height back. A maximised or full-screen window has no room to grow: the views give way."""
    from PySide6.QtCore import QTimer

    state = {"grown": 0}

    def strip_shown(but=None) -> bool:
        # a dock behind another's tab is not visible but still open: its action says so
        return any(d.toggleViewAction().isChecked() and not d.isFloating() for d in docks if d is not but)

    def room() -> int:
        screen = window.screen()
        if screen is None:
            return 0
        return max(screen.availableGeometry().bottom() - window.frameGeometry().bottom(), 0)

    def toggled(dock, on: bool) -> None:
        try:
            if window.isMaximized() or window.isFullScreen():
                return
        except RuntimeError:  # the window is being destroyed
            return
        if on and not strip_shown(dock) and not dock.isFloating():
            views = window.canvas.height()
            want = max(dock.sizeHint().height(), 240)
            grow = min(want, room())
            if grow > 0:
                window.resize(window.width(), window.height() + grow)
                state["grown"] = grow

            def settle():  # the strip's real height, now that it is laid out
                try:
                    short = views - window.canvas.height()
                except RuntimeError:
                    return
                more = min(short, room()) if short > 0 else short
                if more and state["grown"] + more >= 0:
                    window.resize(window.width(), window.height() + more)
                    state["grown"] += more

            QTimer.singleShot(0, settle)
        elif not on and not strip_shown(dock) and state["grown"]:
            give = state["grown"]
            state["grown"] = 0

            def shrink():  # once the layout no longer holds the strip's minimum height
                try:
                    window.resize(window.width(), max(window.height() - give, window.minimumSizeHint().height()))
                except RuntimeError:
                    pass

            QTimer.singleShot(0, shrink)

    for d in docks:
        d.toggleViewAction().toggled.connect(lambda on, d=d: toggled(d, on))
