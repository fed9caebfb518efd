"""A film: an ordered sequence of frames, each a pose, some marked as key-frames.

The frame operations of the thesis's frame mode (Appendix B: SAVE-FRAME, LOAD-FRAME,
COPY-FRAME, INSERT-FRAME, DELETE-FRAME) validate their frame numbers, which are 1-based in
every message, as the animator counts. Storage is three arrays, so a frame costs
3·8 + J·3·8 + 1 bytes (457 B for the 18-joint figure); a figure with translating joints (a
capture's position channels below the root, issue 12) adds a fourth, ``shifts`` (F, J, 3) cm,
which is None for every other figure.
"""

from __future__ import annotations

import numpy as np

from aohm.errors import FrameNumberError
from aohm.model.pose import Pose
from aohm.model.skeleton import Skeleton

DEFAULT_FPS = 25.0


def frame_ranges(numbers, empty: str = "none") -> str:
    """Frame numbers as people read them: [1, 2, 3, 7] → '1-3, 7'; ``empty`` for none."""
    out, start, prev = [], None, None
    for n in numbers:
        if start is None:
            start = prev = n
        elif n == prev + 1:
            prev = n
        else:
            out.append(f"{start}-{prev}" if prev != start else f"{start}")
            start = prev = n
    if start is not None:
        out.append(f"{start}-{prev}" if prev != start else f"{start}")
    return ", ".join(out) if out else empty


class Film:
    def __init__(self, skeleton: Skeleton, roots=None, angles=None, keys=None,
                 fps: float = DEFAULT_FPS, figure: str = "default", shifts=None):
        self.skeleton = skeleton
        j = len(skeleton)
        self.roots = np.zeros((0, 3)) if roots is None else np.asarray(roots, float).reshape(-1, 3)
        self.angles = np.zeros((0, j, 3)) if angles is None else np.asarray(angles, float).reshape(-1, j, 3)
        n = len(self.roots)
        if len(self.angles) != n:
            raise ValueError("roots and angles disagree on the number of frames")
        self.keys = np.ones(n, bool) if keys is None else np.asarray(keys, bool).reshape(n)
        self.fps = float(fps)
        self.figure = figure
        #: (F, J, 3) cm per-frame shifts of the translating joints' offsets, or None when the
        #: figure has no translating joint (then every shift is zero)
        self.shifts = None
        if skeleton.translating.any():
            self.shifts = np.zeros((n, j, 3)) if shifts is None else \
                np.asarray(shifts, float).reshape(n, j, 3).copy()
            self.shifts[:, ~skeleton.translating] = 0.0  # only translating joints slide
        elif shifts is not None and np.any(np.asarray(shifts, float)):
            raise ValueError("shifts given for a figure without translating joints")

    @classmethod
    def single(cls, skeleton: Skeleton, pose: Pose | None = None, **kw) -> "Film":
        pose = pose or Pose.initial(skeleton)
        # copies: editing the film's frame must not change the caller's pose
        return cls(skeleton, pose.root[None].copy(), pose.angles[None].copy(), np.ones(1, bool),
                   shifts=None if pose.shifts is None else pose.shifts[None].copy(), **kw)

    def __len__(self) -> int:
        return len(self.roots)

    @property
    def key_numbers(self) -> list[int]:
        """1-based numbers of the key-frames."""
        return [int(i) + 1 for i in np.flatnonzero(self.keys)]

    def copy(self) -> "Film":
        return Film(self.skeleton, self.roots.copy(), self.angles.copy(), self.keys.copy(), self.fps, self.figure,
                    shifts=self.shifts)  # the constructor copies shifts

    def _index(self, number: int, *, allow_end: bool = False) -> int:
        """0-based index of a 1-based frame number, or FrameNumberError naming the range."""
        n = len(self)
        top = n + 1 if allow_end else n
        if isinstance(number, bool) or not isinstance(number, (int, np.integer)):
            raise FrameNumberError(f"frame number must be a whole number, not {number!r}")
        if not 1 <= number <= top:
            if n == 0 and not allow_end:
                raise FrameNumberError(f"frame {number} does not exist: the film is empty")
            raise FrameNumberError(f"frame {number} does not exist: the film has frames 1 to {top}"
                                   if top else f"frame {number} does not exist")
        return int(number) - 1

    # --- the frame-mode operations ------------------------------------------------------------
    def load_frame(self, number: int) -> Pose:
        i = self._index(number)
        return Pose(self.roots[i].copy(), self.angles[i].copy(),
                    None if self.shifts is None else self.shifts[i].copy())

    def is_key(self, number: int) -> bool:
        return bool(self.keys[self._index(number)])

    def save_frame(self, pose: Pose, number: int | None = None, key: bool = True) -> int:
        """Store ``pose`` as frame ``number`` (replacing it) or after the last frame; returns it."""
        if number is None or number == len(self) + 1:
            return self.insert_frame(pose, len(self) + 1, key)
        i = self._index(number)
        self.roots[i] = pose.root
        self.angles[i] = pose.angles
        if self.shifts is not None:
            self.shifts[i] = self._pose_shifts(pose)
        self.keys[i] = key
        return i + 1

    def insert_frame(self, pose: Pose, number: int, key: bool = True) -> int:
        """Insert ``pose`` so that it becomes frame ``number``; later frames move up by one."""
        i = self._index(number, allow_end=True)
        self.roots = np.insert(self.roots, i, pose.root, axis=0)
        self.angles = np.insert(self.angles, i, pose.angles, axis=0)
        if self.shifts is not None:
            self.shifts = np.insert(self.shifts, i, self._pose_shifts(pose), axis=0)
        self.keys = np.insert(self.keys, i, key)
        return i + 1

    def _pose_shifts(self, pose: Pose) -> np.ndarray:
        """A pose's shifts as this film stores them: zero where the figure does not translate."""
        out = pose.shift_array() * self.skeleton.translating[:, None]
        return out

    def copy_frame(self, source: int, target: int) -> None:
        """Frame ``target`` becomes a copy of frame ``source`` (target may be one past the end)."""
        pose = self.load_frame(source)
        key = self.is_key(source)
        self._index(target, allow_end=True)
        self.save_frame(pose, target, key)

    def delete_frames(self, first: int, last: int | None = None) -> None:
        """Delete frames ``first`` to ``last`` inclusive (a single frame if ``last`` is None)."""
        a = self._index(first)
        b = self._index(last if last is not None else first)
        if b < a:
            raise FrameNumberError(f"cannot delete frames {first} to {last}: the range is reversed")
        sel = np.r_[0:a, b + 1:len(self)]
        self.roots, self.angles, self.keys = self.roots[sel], self.angles[sel], self.keys[sel]
        if self.shifts is not None:
            self.shifts = self.shifts[sel]

    def set_key(self, number: int, key: bool = True) -> None:
        self.keys[self._index(number)] = key

    def take(self, rows, keys=None) -> "Film":
        """A film of the frames at 0-based ``rows`` (an index array or slice; repeats allowed),
        with their shifts; ``keys`` replaces their key marks when given."""
        rows = np.arange(len(self))[rows] if isinstance(rows, slice) else np.asarray(rows, int).reshape(-1)
        marks = self.keys[rows] if keys is None else np.broadcast_to(np.asarray(keys, bool), rows.shape)
        return Film(self.skeleton, self.roots[rows], self.angles[rows], marks, self.fps, self.figure,
                    shifts=None if self.shifts is None else self.shifts[rows])

    def joined(self, *parts: "Film") -> "Film":
        """This film's settings (figure, fps) with the frames of ``parts`` one after another."""
        parts = [p for p in parts if len(p)] or [self.take([])]
        shifts = None
        if self.shifts is not None:
            shifts = np.concatenate([p.shifts if p.shifts is not None else np.zeros(p.angles.shape)
                                     for p in parts])
        return Film(self.skeleton, np.concatenate([p.roots for p in parts]),
                    np.concatenate([p.angles for p in parts]), np.concatenate([p.keys for p in parts]),
                    self.fps, self.figure, shifts=shifts)

    def frames(self, numbers) -> "Film":
        idx = [self._index(n) for n in numbers]
        return Film(self.skeleton, self.roots[idx], self.angles[idx], self.keys[idx], self.fps, self.figure,
                    shifts=None if self.shifts is None else self.shifts[idx])
