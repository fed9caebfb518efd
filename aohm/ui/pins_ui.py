"""Pins in the window: a shortcut pins or releases the selected joint, and the views draw the
pins that hold at the frame on show (green where held, red where the limb cannot reach).

Film → Pin or release the selected joint (Shift+N): the joint is pinned where it is, from the
key at or before the frame on show to the next key (``aohm.editor.pin_commands.toggle_pin``),
or, when a pin of it holds there, released. The inbetweener's own contacts (stage 2: a hand or
a foot that stays put between two keys) are drawn too, blue in the views and on the timeline's
second row; Shift+N keeps one as a pin, Film → Let go or hold the selected joint's contact
(Shift+R) lets it go in that gap (or holds it again). Every change is an undoable film edit. While a pin
holds at a key, a drag of any joint, the pelvis included, leaves the pinned joint where it is
(the session holds the pins at each step of the drag).
"""

from __future__ import annotations

import numpy as np

from PySide6.QtCore import QTimer
from PySide6.QtGui import QColor

from aohm.editor.pin_commands import toggle_pin, toggle_release
from aohm.errors import AohmError
from aohm.interp.pins import PIN_TOLERANCE, automatic_contacts, misses
from aohm.kinematics.fk import forward_pose

#: Half the size of a pin's mark in the views (cm).
MARK = 6.0
HELD = (0.20, 0.90, 0.35, 1.0)
NOT_HELD = (0.95, 0.25, 0.20, 1.0)
AUTOMATIC = (0.35, 0.75, 1.00, 1.0)  # a contact the inbetweener holds (stage 2)
BAR_HELD, BAR_MISSED = QColor(60, 220, 100), QColor(240, 70, 60)
BAR_RELEASED, BAR_AUTOMATIC = QColor(200, 140, 60), QColor(90, 190, 255, 170)
#: A film longer than this finds its contacts once its edits pause (``QUIET_MS``), not at every
#: edit: a 10 000-frame walk's contacts take 0.25 s, which a weight slider's step cannot wait for
LONG_FILM = 2000
QUIET_MS = 150


def pin_marks(pins, pose, skeleton, frame: int, automatic=(), posed=None):
    """Line segments (S, 2, 3) and colours (S, 4) marking the pins that hold at 1-based
    ``frame``: a three-axis star at each pin point, green where the joint is on it, red where
    not; and a blue star on each joint whose contact the inbetweener holds there (``automatic``:
    joint indices; ``posed``: the pose's world placement when known, as the session caches it)."""
    on = [p for p in pins or () if p.first <= frame <= p.last and not p.release]
    if not on and not len(automatic):
        return None
    posed = forward_pose(skeleton, pose) if posed is None else posed
    seg, col = [], []
    stars = [
        (
            pin.point,
            HELD
            if np.linalg.norm(posed.positions[skeleton.index[pin.joint]] - pin.point) <= PIN_TOLERANCE
            else NOT_HELD,
        )
        for pin in on
    ]
    stars += [(posed.positions[j], AUTOMATIC) for j in automatic]
    for p, colour in stars:
        for k in range(3):
            a, b = p.copy(), p.copy()
            a[k] -= MARK
            b[k] += MARK
            seg.append((a, b))
        for d in ((1, 1, 0), (1, -1, 0), (0, 1, 1), (0, 1, -1)):  # a star: the axes and diagonals
            v = np.array(d, float) * MARK * 0.7
            seg.append((p - v, p + v))
        col += [colour] * 7
    return np.array(seg, np.float32), np.array(col, np.float32)


_CACHE: dict = {}


def _film_parts(window):
    """The film's automatic contacts and its timeline bars, computed once per film revision
    (not at each step of a drag: the whole film's contacts and pins are read when it ends)."""
    s = window.session
    state = (id(s.film), s.revision, len(s.film))
    was = _CACHE.get("state")
    if was is not None and s.gesture_open and was[0] == state[0] and was[2] == state[2]:
        return _CACHE["auto"], _CACHE["bars"]  # a drag under way: the bars follow when it ends
    if was != state:
        auto = automatic_contacts(s.film)
        missed = {m.pin for m in misses(s.film)}
        bars = [(a, b, BAR_AUTOMATIC, 1) for a, b, _, _ in auto]
        bars += [
            (p.first, p.last, BAR_RELEASED if p.release else BAR_MISSED if i in missed else BAR_HELD, 0)
            for i, p in enumerate(s.film.pins or ())
        ]
        # the contacts' ranges and joints as arrays: which hold at a frame is one test per frame
        # (a 10 000-frame walk has thousands of them; a loop over them cost 12 ms a frame in playback)
        spans = np.array([(a, b, end) for a, b, _, end in auto], int).reshape(-1, 3)
        _CACHE.update(state=state, auto=auto, bars=bars, spans=spans)
    return _CACHE["auto"], _CACHE["bars"]


def _refresh(window, film_changed: bool = True, stale_ok: bool = False) -> None:
    """The views' pin marks at the frame on show; the timeline's bars only when the film changed
    (a frame step or a pose edit leaves them as they are). ``stale_ok``: the contacts last found
    will do (a long film's are found again when its edits pause, :data:`QUIET_MS`)."""
    s, canvas = window.session, window.canvas
    later = getattr(window, "_pins_later", None)
    if stale_ok and later is not None and later.isActive() and "bars" in _CACHE:
        bars = _CACHE["bars"]
    else:
        _, bars = _film_parts(window)
    frame = s.current or 1
    spans = _CACHE["spans"]
    here = spans[(spans[:, 0] <= frame) & (frame <= spans[:, 1]), 2].tolist()
    canvas.scene.pin_marks = pin_marks(s.film.pins, s.pose, s.skeleton, frame, here, s.posed())
    if film_changed:
        window.timeline.strip.set_bars(bars)
    canvas.update()


def toggle(window) -> None:
    s = window.session
    if s.selected is None:
        raise AohmError("choose a joint first (a hand or a foot), then pin it with Shift+N")
    window.push(lambda: toggle_pin(s, s.skeleton.names[s.selected]))


def release(window) -> None:
    s = window.session
    if s.selected is None:
        raise AohmError("choose a hand or a foot first, then release its contact with Shift+R")
    window.push(lambda: toggle_release(s, s.skeleton.names[s.selected]))


def install(window) -> None:
    a = window._act(
        "pin",
        "Pin or release the selected joint",
        lambda: toggle(window),
        "Shift+N",
        tip="hold the selected joint where it is up to the next key, or release its pin there",
    )
    r = window._act(
        "release_contact",
        "Let go or hold the selected joint's contact",
        lambda: release(window),
        "Shift+R",
        tip="the inbetweener holds hands and feet that stay put between two keys (blue): "
        "let it go in the gap on show, or hold it again",
    )
    for m in window.menuBar().actions():
        if m.text().replace("&", "") == "Film":
            m.menu().addSeparator()
            m.menu().addAction(a)
            m.menu().addAction(r)
    ev = window.session.events
    later = QTimer(window)
    later.setSingleShot(True)
    later.setInterval(QUIET_MS)
    later.timeout.connect(lambda: _refresh(window))
    window._pins_later = later

    def film_changed(*_):
        if len(window.session.film) > LONG_FILM and "spans" in _CACHE:
            later.start()  # (re)started: the contacts are found when the edits pause
        else:
            _refresh(window)

    ev.film.connect(film_changed)
    # a frame step sends the frame and then the pose: the marks follow the pose, once
    ev.pose.connect(lambda *_: _refresh(window, film_changed=False, stale_ok=True))
    _refresh(window)
