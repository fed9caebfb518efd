"""What the renderer draws: the figure's pose, the film around it and the overlays.

Plain Python, no GL: the canvas and the off-screen exporter fill one in and hand it to
:class:`aohm.render.renderer.FigureRenderer`. Forward kinematics of the whole film runs once,
batched, when first needed (motion paths, framing the film) and is kept while the film's
arrays stay the same, so stepping through frames only indexes into it; onion skin without
that cache poses just its few frames.
"""

from __future__ import annotations

import numpy as np

from aohm.kinematics.fk import Posed, forward, forward_film, forward_pose
from aohm.model.film import Film
from aohm.model.pose import Pose
from aohm.model.skeleton import Skeleton
from aohm.render.geometry import figure_points, joint_matrices
from aohm.render.overlays import PLANES, onion_frames
from aohm.render.theme import DARK, THEMES, Theme


class Scene:
    def __init__(self, skeleton: Skeleton, theme: Theme | str = DARK):
        self.skeleton = skeleton
        self.theme = THEMES[theme] if isinstance(theme, str) else theme
        self.pose: Pose | None = Pose.initial(skeleton)
        self.posed: Posed = forward_pose(skeleton, self.pose)
        self.film: Film | None = None
        self._film_posed: Posed | None = None
        self._film_token = None
        self.current = 1
        self.selected: int | None = None
        self.selection: tuple[int, ...] = ()  # joints selected with the active one (multi-select)
        self.handles = None  # (segments, colours) of the view handles, or None
        self.onion = False
        self.onion_before = 3
        self.onion_after = 3
        self.path_joint: int | None = None
        self.cursor: np.ndarray | None = None
        self.cursor_plane = "xy"
        self.swivel = None
        self.envelopes: set[str] = set()  # end joints whose reach envelopes are shown
        self.grid = True
        self.axes = True
        self.labels = True
        self.solid = False  # shaded solid boxes instead of the wire-frame (current pose)
        self.xray = False  # with solid: see-through boxes, edges drawn over them
        self.markers = True  # the joint dots (``aohm render`` leaves them off unless asked)
        self.caption: str | None = None  # e.g. "frame 3 / 50", drawn at the bottom left
        self.balance = False  # the centre of mass, its floor point and the support polygon

    # --- setters that keep the derived arrays in step --------------------------------------
    def set_pose(self, pose: Pose | None) -> None:
        """Show ``pose``; the same pose object again (a film event and a pose event for one
        edit) is not posed twice."""
        if pose is not None and pose is self.pose:
            return
        self.pose = pose
        if pose is not None:
            self.posed = forward_pose(self.skeleton, pose)

    def set_film(self, film: Film | None, current: int = 1, revision=None, pose: Pose | None = None) -> None:
        """Show frame ``current`` of ``film``. The same film unchanged keeps its cached forward
        kinematics (the editor calls this on every frame change); any change to the film's
        frames, keys or figure drops it. ``revision`` names the film's state (the editing
        session's revision, new with every edit): given, it is trusted and the film is not
        read; None (the off-screen exporter) checks the film's arrays instead. ``pose``: the
        frame's pose when the caller has it (the editing session does), so it is posed once."""
        token = film_token(film) if revision is None or film is None else ("revision", id(film), revision)
        if film is not None and film is self.film and token == self._film_token:
            self.set_frame(current, pose)
            return
        self.film = film
        self._film_posed = None
        self._film_token = token
        if film is None or len(film) == 0:
            self.film = None
            self._film_token = None
            return
        if film.skeleton is not self.skeleton:
            self.skeleton = film.skeleton
        self.set_frame(current, pose)

    def set_current(self, current: int) -> None:
        """Step to frame ``current`` of the film already shown. A film shown by revision is
        taken as unchanged (a change comes with a new revision through :meth:`set_film`);
        otherwise its arrays are checked, at the cost of a checksum, not of forward kinematics."""
        if self.film is None:
            self.current = int(current)
            return
        if isinstance(self._film_token, tuple) and self._film_token[:1] == ("revision",):
            self.set_frame(current)
            return
        self.set_film(self.film, current)

    @property
    def film_posed(self) -> Posed | None:
        """Forward kinematics of every frame of the film, batched, computed when first needed
        (motion path, framing the film) and kept until the film changes."""
        if self._film_posed is None and self.film is not None:
            self._film_posed = forward_film(self.film)
        return self._film_posed

    def set_frame(self, current: int, pose: Pose | None = None) -> None:
        """Show film frame ``current`` (1-based) as the pose (``pose``: that frame's pose, given
        by a caller who has it)."""
        self.current = int(current)
        if self.film is None:
            return
        i = min(max(self.current - 1, 0), len(self.film) - 1)  # (np.clip on one number costs 10 µs)
        fp = self._film_posed
        if pose is not None:
            # the film's cached kinematics already hold the frame (playback, a frame step): a
            # pose equal to it is not posed again (0.5 ms a frame, most of a step's own work)
            if fp is None or pose is self.pose or not _is_frame(pose, self.film, i):
                self.set_pose(pose)
                return
        self.pose = pose
        if fp is not None:
            self.posed = Posed(
                fp.positions[i], fp.rotations[i], fp.effectors[i], None if fp.shifts is None else fp.shifts[i]
            )
        else:
            self.posed = forward(
                self.skeleton,
                self.film.roots[i],
                self.film.angles[i],
                None if self.film.shifts is None else self.film.shifts[i],
            )

    def set_cursor(self, xyz, plane: str = "xy") -> None:
        if plane not in PLANES:
            raise ValueError(f"cursor plane must be one of {PLANES}")
        self.cursor = None if xyz is None else np.asarray(xyz, float).reshape(3)
        self.cursor_plane = plane

    # --- what to draw ----------------------------------------------------------------------
    def figure_instances(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint matrices (K, J, 3, 4) of every figure to draw and their colours (K, 4):
        onion-skin frames first (faded; key-frames and inbetweens in their own colours),
        the current pose last."""
        mats = [joint_matrices(self.posed, self.skeleton)[None]]
        cols = [np.asarray(self.theme.figure, np.float32)[None]]
        if self.onion and self.film is not None:
            idx, alpha = onion_frames(len(self.film), self.current, self.onion_before, self.onion_after)
            if len(idx):
                fp = self._film_posed
                if fp is not None:
                    m = joint_matrices(
                        Posed(
                            fp.positions[idx],
                            fp.rotations[idx],
                            fp.effectors[idx],
                            None if fp.shifts is None else fp.shifts[idx],
                        ),
                        self.skeleton,
                    )
                else:  # only the onion frames: O(onion) per step even right after an edit
                    m = joint_matrices(
                        forward(
                            self.skeleton,
                            self.film.roots[idx],
                            self.film.angles[idx],
                            None if self.film.shifts is None else self.film.shifts[idx],
                        ),
                        self.skeleton,
                    )
                # before and after in their own tints (fading with distance); a key-frame's
                # ghost in the full tint, an inbetween's half-way to the plain ghost grey
                th = self.theme
                side = np.where((idx < self.current - 1)[:, None], th.onion_before, th.onion_after)
                grey = np.asarray(th.onion_inbetween, float)
                base = np.where(self.film.keys[idx][:, None], side, 0.5 * side + 0.5 * grey)
                c = base.astype(np.float32)
                c[:, 3] = alpha
                mats.insert(0, m)
                cols.insert(0, c)
        return np.concatenate(mats), np.concatenate(cols)

    def bounds_points(self, whole_film: bool = True) -> np.ndarray:
        """Points a framing must fit: the figure in its pose and, with ``whole_film``, every
        joint of every frame of the film (an export's still camera sees the whole motion)."""
        pts = [figure_points(self.skeleton, self.posed)]
        if whole_film and self.film_posed is not None:
            fp = self.film_posed
            pts.append(fp.positions.reshape(-1, 3))
            pts.append(fp.effectors.reshape(-1, 3))
        return np.concatenate(pts)


def _is_frame(pose: Pose, film: Film, i: int) -> bool:
    """Is ``pose`` exactly the film's frame ``i`` (0-based)?"""
    if not (np.array_equal(pose.root, film.roots[i]) and np.array_equal(pose.angles, film.angles[i])):
        return False
    if film.shifts is None or pose.shifts is None:
        return (film.shifts is None or not film.shifts[i].any()) and (pose.shifts is None or not pose.shifts.any())
    return np.array_equal(pose.shifts, film.shifts[i])


def film_token(film: Film | None):
    """A cheap fingerprint of what the film shows: the objects, their shapes and a weighted
    checksum of every value (a few tenths of a millisecond for a 1000-frame capture, against
    tens for its forward kinematics). Frames edited in place change the checksum."""
    if film is None:
        return None
    arrays = (film.roots, film.angles, film.keys)
    sums = []
    for a in arrays:
        a = np.asarray(a, float)
        if a.size:
            rows = a.reshape(len(a), -1) @ _weights(a.size // len(a), 1)
            sums.append(float(rows @ _weights(len(rows), 2)))
        else:  # a film without frames
            sums.append(0.0)
    return (id(film), id(film.skeleton), *(id(a) for a in arrays), *(np.shape(a) for a in arrays), *sums)


_WEIGHTS: dict = {}


def _weights(n: int, salt: int) -> np.ndarray:
    """Fixed pseudo-random weights, so swapping two values also changes the checksum."""
    w = _WEIGHTS.get((n, salt))
    if w is None:
        w = _WEIGHTS[(n, salt)] = np.random.default_rng(salt).uniform(0.5, 1.5, n)
    return w
