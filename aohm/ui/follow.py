"""The window following the session: the film, the frame on show (every frame of ANIMATE
comes through here), the pose and the selected joint go to the canvas; ANIMATE's check mark
follows the timeline's play / stop. The playback clock says which frame is due
(:mod:`aohm.ui.playback`), the timeline holds it (:mod:`aohm.ui.timeline`), the canvas draws
the frame (:mod:`aohm.ui.canvas`)."""

from __future__ import annotations


def follow_session(window) -> None:
    """Connect the session's events to the canvas and show what the session has now."""
    c, s = window.canvas, window.session
    ev = s.events

    # the session's pose is the frame's (set before any event): the canvas poses it once,
    # and the pose event that follows is the same object, so nothing is posed again
    def film_changed(*_):
        c.set_skeleton(s.skeleton)
        c.set_film(s.film, s.current, s.revision, s.pose)

    ev.film.connect(lambda *_: window._guard(film_changed))
    # a frame change (playback) reads nothing of the film unless its revision is new
    ev.frame.connect(
        lambda cur: window._guard(c.set_film, s.film, cur, s.revision, s.pose if cur == s.current else None)
    )
    ev.pose.connect(lambda pose: window._guard(c.set_pose, pose))
    ev.selection.connect(lambda j: window._guard(c.set_selected_joint, j, s.selection))
    # the motion path follows the selected joint while it is shown
    ev.selection.connect(
        lambda j: window._guard(c.set_path_joint, j) if window.actions["show_path"].isChecked() else None
    )
    window._guard(film_changed)


def follow_timeline(window) -> None:
    """ANIMATE is checked while the timeline plays (it stops at the end, or on a click)."""
    window.timeline.playing_changed.connect(window.actions["animate"].setChecked)
