"""Pins in the window: a shortcut pins or releases the selected joint, and the views draw the
pins that hold at the frame on show (green where held, red where the limb cannot reach).

Film → Pin or release the selected joint (Shift+N): the joint is pinned where it is, from the
key at or before the frame on show to the next key (``aohm.editor.pin_commands.toggle_pin``),
or, when a pin of it holds there, released. Every change is an undoable film edit. While a pin
holds at a key, a drag of any joint, the pelvis included, leaves the pinned joint where it is
(the session holds the pins at each step of the drag).
"""

from __future__ import annotations

import numpy as np

from aohm.editor.pin_commands import toggle_pin
from aohm.errors import AohmError
from aohm.interp.pins import PIN_TOLERANCE
from aohm.kinematics.fk import forward_pose

#: Half the size of a pin's mark in the views (cm).
MARK = 6.0
HELD = (0.20, 0.90, 0.35, 1.0)
NOT_HELD = (0.95, 0.25, 0.20, 1.0)


def pin_marks(pins, pose, skeleton, frame: int):
    """Line segments (S, 2, 3) and colours (S, 4) marking the pins that hold at 1-based
    ``frame``: a three-axis star at each pin point, green where the joint is on it."""
    on = [p for p in pins or () if p.first <= frame <= p.last]
    if not on:
        return None
    posed = forward_pose(skeleton, pose)
    seg, col = [], []
    for pin in on:
        p = pin.point
        held = np.linalg.norm(posed.positions[skeleton.index[pin.joint]] - p) <= PIN_TOLERANCE
        for k in range(3):
            a, b = p.copy(), p.copy()
            a[k] -= MARK
            b[k] += MARK
            seg.append((a, b))
        for d in ((1, 1, 0), (1, -1, 0), (0, 1, 1), (0, 1, -1)):          # a star: the axes and diagonals
            v = np.array(d, float) * MARK * 0.7
            seg.append((p - v, p + v))
        col += [HELD if held else NOT_HELD] * 7
    return np.array(seg, np.float32), np.array(col, np.float32)


def _refresh(window) -> None:
    s, canvas = window.session, window.canvas
    canvas.scene.pin_marks = pin_marks(s.film.pins, s.pose, s.skeleton, s.current or 1) if s.film.pins else None
    canvas.update()


def toggle(window) -> None:
    s = window.session
    if s.selected is None:
        raise AohmError("choose a joint first (a hand or a foot), then pin it with Shift+N")
    window.push(lambda: toggle_pin(s, s.skeleton.names[s.selected]))


def install(window) -> None:
    a = window._act("pin", "Pin or release the selected joint", lambda: toggle(window), "Shift+N",
                    tip="hold the selected joint where it is up to the next key, or release its pin there")
    for m in window.menuBar().actions():
        if m.text().replace("&", "") == "Film":
            m.menu().addSeparator()
            m.menu().addAction(a)
    ev = window.session.events
    for e in (ev.film, ev.frame, ev.pose):
        e.connect(lambda *_: _refresh(window))
    _refresh(window)
