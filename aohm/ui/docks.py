"""A dock the window shows on demand: placed, hidden until asked for, and toggled by an action
in one of the menus (the curve view, the Layers panel). Written once so that every such dock is
found, sized and named the same way."""

from __future__ import annotations


def install_dock(window, dock, area, orientation, size: int, text: str, shortcut: str, tip: str,
                 menu: str, action: str):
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
