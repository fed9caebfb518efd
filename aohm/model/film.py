"""A film: its key-frames, how to go between them, and the frames evaluated from them.

The keys are the animation (thesis section 3.2.2: the animator makes key-frames, the system the
inbetweens). A film holds, frame by frame:

- ``roots`` (F, 3) cm and ``angles`` (F, J, 3) degrees (θ, φ, ψ per joint) — at a key the key's
  own pose, elsewhere the evaluated inbetween (a cache that ``aohm.interp.live`` keeps current);
  a figure with translating joints (a capture's position channels below the root) adds
  ``shifts`` (F, J, 3) cm, None for every other figure;
- ``keys`` (F,): whole-pose keys (SAVE-FRAME's); ``joint_keys`` (F, J): keys of single joints
  between whole keys (the right arm keyed at 12, 18 and 24 while the legs keep their keys at 1
  and 30; the root's translation belongs to the root joint);
- ``baked`` (F,): inbetweens kept exactly as they were stored, not evaluated — every film saved
  before keys were live (format 1 and 2) has them, so it opens as it was saved; the gaps beside
  a key that is then edited are evaluated from then on;
- the inbetweening settings (``aohm.model.gaps``): ``tcb`` (F, 3) the spline's tension,
  continuity and bias at each key, ``ease`` (F, 2) and ``mode`` (F,) of the gap a key starts,
  ``tangent`` (F,) each key's tangent type (codes into ``aohm.model.gaps.TANGENTS``),
  and ``flight`` (F,): the gap a key starts is in the air (a run of such gaps is one flight,
  from the key that takes off to the key that lands; ``aohm.interp.flight``).

Every edit of keys through the frame-mode operations (Appendix B: SAVE-FRAME, LOAD-FRAME,
COPY-FRAME, INSERT-FRAME, DELETE-FRAME) marks the frames it changed in ``stale``; the
inbetweener's ``settle`` evaluates what they reach and clears the mark. Frame numbers are 1-based
in every message, as the animator counts.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from aohm.errors import FrameNumberError
from aohm.model.gaps import DEFAULT_INBETWEENING, DEFAULT_MODE, DEFAULT_TANGENT, MODES, TANGENTS, Inbetweening
from aohm.model.pose import Pose
from aohm.model.skeleton import Skeleton

if TYPE_CHECKING:
    from aohm.model.layers import Layer

DEFAULT_FPS = 25.0
_DEFAULT_MODE_CODE = MODES.index(DEFAULT_MODE)
_DEFAULT_TANGENT_CODE = TANGENTS.index(DEFAULT_TANGENT)


def frame_ranges(numbers, empty: str = "none") -> str:
    """Frame numbers as people read them: [1, 2, 3, 7] → '1-3, 7'; ``empty`` for none."""
    out: list[str] = []
    start = prev = None
    for n in numbers:
        if start is None:
            start = prev = n
        elif prev is not None and n == prev + 1:
            prev = n
        else:
            out.append(f"{start}-{prev}" if prev != start else f"{start}")
            start = prev = n
    if start is not None:
        out.append(f"{start}-{prev}" if prev != start else f"{start}")
    return ", ".join(out) if out else empty


class Film:
    #: the per-frame arrays besides ``shifts``, in the order the frame operations carry them
    PER_FRAME = ("roots", "angles", "keys", "joint_keys", "baked", "tcb", "ease", "mode", "tangent", "flight")

    def __init__(
        self,
        skeleton: Skeleton,
        roots=None,
        angles=None,
        keys=None,
        fps: float = DEFAULT_FPS,
        figure: str = "default",
        shifts=None,
        *,
        joint_keys=None,
        baked=None,
        tcb=None,
        ease=None,
        mode=None,
        tangent=None,
        flight=None,
        inbetweening: Inbetweening = DEFAULT_INBETWEENING,
    ):
        """``baked`` defaults to every inbetween given (frames handed in are kept as they are
        until an edit next to them); the inbetweener passes False for the frames it made."""
        self.skeleton = skeleton
        j = len(skeleton)
        self.roots = np.zeros((0, 3)) if roots is None else np.asarray(roots, float).reshape(-1, 3)
        self.angles = np.zeros((0, j, 3)) if angles is None else np.asarray(angles, float).reshape(-1, j, 3)
        n = len(self.roots)
        if len(self.angles) != n:
            raise ValueError("roots and angles disagree on the number of frames")
        self.keys = np.ones(n, bool) if keys is None else np.asarray(keys, bool).reshape(n).copy()
        self.joint_keys = (
            np.zeros((n, j), bool) if joint_keys is None else np.asarray(joint_keys, bool).reshape(n, j).copy()
        )
        self.joint_keys[self.keys] = False  # a whole key keys every joint already
        self.baked = ~self.keys if baked is None else np.asarray(baked, bool).reshape(n) & ~self.keys
        self.tcb = np.zeros((n, 3)) if tcb is None else np.asarray(tcb, float).reshape(n, 3).copy()
        self.ease = np.zeros((n, 2)) if ease is None else np.asarray(ease, float).reshape(n, 2).copy()
        self.mode = (
            np.full(n, _DEFAULT_MODE_CODE, np.int8) if mode is None else np.asarray(mode, np.int8).reshape(n).copy()
        )
        self.tangent = (
            np.full(n, _DEFAULT_TANGENT_CODE, np.int8)
            if tangent is None
            else np.asarray(tangent, np.int8).reshape(n).copy()
        )
        self.flight = np.zeros(n, bool) if flight is None else np.asarray(flight, bool).reshape(n).copy()
        self.inbetweening = inbetweening
        self.fps = float(fps)
        self.figure = figure
        #: runs (lo, hi, unbake) of 0-based frames whose keys or settings changed since the last
        #: ``settle`` (lo == hi: a key removed, or two runs joined, just before frame lo), or
        #: None when every frame is current
        self.stale: list[tuple[int, int, bool]] | None = None
        #: animation layers over the keys (``aohm.model.layers``), or None; with layers the
        #: frames above are the layered result and ``base_roots`` / ``base_angles`` hold the
        #: keys and inbetweens beneath them (per-frame columns like the others)
        self.layers: tuple[Layer, ...] | None = None
        #: pins (``aohm.model.pins``): joints held at world points over frame ranges, or None
        self.pins: tuple | None = None
        self.base_roots: np.ndarray  # (F, 3), set with the layers
        self.base_angles: np.ndarray  # (F, J, 3)
        #: (path, line of each frame) of a film as its reader found it, set by that reader only
        #: (a copy or an edit does not carry it): a check of its frames names the line
        self.source: tuple[object, object]
        #: (F, J, 3) cm per-frame shifts of the translating joints' offsets, or None when the
        #: figure has no translating joint (then every shift is zero)
        self.shifts: np.ndarray | None = None
        if skeleton.translating.any():
            self.shifts = np.zeros((n, j, 3)) if shifts is None else np.asarray(shifts, float).reshape(n, j, 3).copy()
            self.shifts[:, ~skeleton.translating] = 0.0  # only translating joints slide
        elif shifts is not None and np.any(np.asarray(shifts, float)):
            raise ValueError("shifts given for a figure without translating joints")

    @classmethod
    def single(cls, skeleton: Skeleton, pose: Pose | None = None, **kw) -> "Film":
        pose = pose or Pose.initial(skeleton)
        # copies: editing the film's frame must not change the caller's pose
        return cls(
            skeleton,
            pose.root[None].copy(),
            pose.angles[None].copy(),
            np.ones(1, bool),
            shifts=None if pose.shifts is None else pose.shifts[None].copy(),
            **kw,
        )

    def __len__(self) -> int:
        return len(self.roots)

    @property
    def key_numbers(self) -> list[int]:
        """1-based numbers of the whole-pose key-frames."""
        return [int(i) + 1 for i in np.flatnonzero(self.keys)]

    def keyed(self) -> np.ndarray:
        """(F, J) bool: where each joint has a key (a whole key or its own)."""
        return self.joint_keys | self.keys[:, None]

    def joint_key_numbers(self) -> dict[str, list[int]]:
        """{joint: 1-based frames of its own keys (between whole keys)} for the joints that have any."""
        out = {}
        for j in np.flatnonzero(self.joint_keys.any(axis=0)):
            out[self.skeleton.names[j]] = [int(i) + 1 for i in np.flatnonzero(self.joint_keys[:, j])]
        return out

    def _columns(self) -> dict:
        """The per-frame arrays by name (shifts included when the figure has them)."""
        cols = {name: getattr(self, name) for name in self.PER_FRAME}
        if self.shifts is not None:
            cols["shifts"] = self.shifts
        if self.layers:
            cols["base_roots"], cols["base_angles"] = self.base_roots, self.base_angles
        return cols

    def _with(self, cols: dict, stale=None) -> "Film":
        """A film of these per-frame arrays with this film's settings (the arrays are taken)."""
        out = Film.__new__(Film)
        out.skeleton, out.fps, out.figure, out.inbetweening = self.skeleton, self.fps, self.figure, self.inbetweening
        out.shifts = None
        out.layers = self.layers if "base_angles" in cols else None
        out.pins = getattr(self, "pins", None)
        for name, value in cols.items():
            setattr(out, name, value)
        out.stale = stale
        return out

    def copy(self) -> "Film":
        return self._with(
            {k: v.copy() for k, v in self._columns().items()}, None if self.stale is None else list(self.stale)
        )

    def _index(self, number: int, *, allow_end: bool = False) -> int:
        """0-based index of a 1-based frame number, or FrameNumberError naming the range."""
        n = len(self)
        top = n + 1 if allow_end else n
        if isinstance(number, bool) or not isinstance(number, (int, np.integer)):
            raise FrameNumberError(f"frame number must be a whole number, not {number!r}")
        if not 1 <= number <= top:
            if n == 0 and not allow_end:
                raise FrameNumberError(f"frame {number} does not exist: the film is empty")
            raise FrameNumberError(
                f"frame {number} does not exist: the film has frames 1 to {top}"
                if top
                else f"frame {number} does not exist"
            )
        return int(number) - 1

    # --- what changed since the frames were last evaluated ------------------------------------
    def mark(self, lo: int, hi: int | None = None, unbake: bool = True) -> None:
        """Frames ``lo``..``hi`` (0-based, end exclusive; default one frame) changed their keys
        or settings: the inbetweener re-evaluates what they reach at the next settle. ``hi ==
        lo`` marks the place between two frames (a key removed there, two runs joined).
        ``unbake``: the gaps beside the changed keys are evaluated from now on even where their
        frames were baked (an edit of a key); False only re-evaluates what is not baked (runs of
        frames joined, each keeping its own inbetweens)."""
        hi = lo + 1 if hi is None else hi
        self.stale = [*(self.stale or ()), (int(lo), int(hi), bool(unbake))]

    def _shift_layers(self, at: int, by: int) -> None:
        """Frames from ``at`` on moved by ``by``: the layers' ranges and keys move with them."""
        if self.layers:
            from aohm.model.layers import shifted

            self.layers = shifted(self.layers, at, by)
            if not self.layers:  # none left: the frames are the base again
                self.roots, self.angles = self.base_roots, self.base_angles
                self.layers = None
            else:  # a layer cut short or gone: the frames follow
                from aohm.model.layer_blend import recompose_spans

                recompose_spans(self)

    def _shift_pins(self, at: int, by: int) -> None:
        """Frames from ``at`` on moved by ``by``: the pins' ranges move with them."""
        if self.pins:
            from aohm.model.pins import shifted

            self.pins = shifted(self.pins, at, by)

    def _shift_stale(self, at: int, by: int) -> None:
        """Frames from ``at`` on moved by ``by`` (an insert, or a delete of -by frames)."""
        if self.stale is None:
            return

        def move(f):
            if by > 0:
                return f + by if f >= at else f
            return max(at, f + by) if f > at else f

        self.stale = [(move(a), max(move(a), move(b)), u) for a, b, u in self.stale]

    # --- the frame-mode operations ------------------------------------------------------------
    def load_frame(self, number: int) -> Pose:
        i = self._index(number)
        return Pose(self.roots[i].copy(), self.angles[i].copy(), None if self.shifts is None else self.shifts[i].copy())

    def is_key(self, number: int) -> bool:
        return bool(self.keys[self._index(number)])

    def save_frame(self, pose: Pose, number: int | None = None, key: bool = True) -> int:
        """Store ``pose`` as frame ``number`` (replacing it) or after the last frame; returns it.
        ``key``: the frame becomes a whole key (SAVE-FRAME); False: an inbetween again, which
        the next settle evaluates from the keys."""
        if number is None or number == len(self) + 1:
            return self.insert_frame(pose, len(self) + 1, key)
        i = self._index(number)
        self.roots[i] = pose.root
        self.angles[i] = pose.angles
        if self.shifts is not None:
            self.shifts[i] = self._pose_shifts(pose)
        self.keys[i] = key
        self.joint_keys[i] = False
        self.baked[i] = False
        self.mark(i)
        return i + 1

    def key_joints(self, number: int, joints, pose: Pose | None = None) -> None:
        """Key only ``joints`` (indices) at frame ``number``, at their values in ``pose`` (the
        frame's own values when None); the other joints keep following their own keys."""
        i = self._index(number)
        joints = np.asarray(joints, int).reshape(-1)
        if pose is not None:
            self.angles[i, joints] = pose.angles[joints]
            if 0 in joints or (pose.root != self.roots[i]).any():
                self.roots[i] = pose.root
            if self.shifts is not None:
                self.shifts[i, joints] = self._pose_shifts(pose)[joints]
        if not self.keys[i]:
            self.joint_keys[i, joints] = True
        self.baked[i] = False
        self.mark(i)

    def unkey(self, number: int, joints=None) -> None:
        """Frame ``number`` stops being a key (of ``joints`` only when given): it follows the
        keys around it from the next settle."""
        i = self._index(number)
        if joints is None:
            self.keys[i] = False
            self.joint_keys[i] = False
        else:
            joints = np.asarray(joints, int).reshape(-1)
            if self.keys[i]:  # a whole key loses some joints: the rest stay keyed on their own
                self.keys[i] = False
                self.joint_keys[i] = True
            self.joint_keys[i, joints] = False
        self.baked[i] = False
        self.mark(i)

    def insert_frame(self, pose: Pose, number: int, key: bool = True) -> int:
        """Insert ``pose`` so that it becomes frame ``number``; later frames move up by one.
        The gap settings of the key it follows are its own (the new gap goes as the old one)."""
        i = self._index(number, allow_end=True)
        prev = max(i - 1, 0)
        row = {
            "roots": pose.root,
            "angles": pose.angles,
            "keys": key,
            "joint_keys": False,
            "baked": False,
            "tcb": self.tcb[prev] if len(self) else 0.0,
            "ease": self.ease[prev] if len(self) else 0.0,
            "mode": self.mode[prev] if len(self) else _DEFAULT_MODE_CODE,
            "tangent": self.tangent[prev] if len(self) else _DEFAULT_TANGENT_CODE,
            "flight": bool(self.flight[prev]) if len(self) else False,
        }
        for name in self.PER_FRAME:
            setattr(self, name, np.insert(getattr(self, name), i, row[name], axis=0))
        if self.shifts is not None:
            self.shifts = np.insert(self.shifts, i, self._pose_shifts(pose), axis=0)
        if self.layers:  # the base beneath the new frame: found from the pose at the next settle
            self.base_roots = np.insert(self.base_roots, i, pose.root, axis=0)
            self.base_angles = np.insert(self.base_angles, i, pose.angles, axis=0)
            self._shift_layers(i, 1)
            if self.layers:  # the frame shows the pose given (its base follows at settle)
                self.roots[i], self.angles[i] = pose.root, pose.angles
        self._shift_pins(i, 1)
        self._shift_stale(i, 1)
        self.mark(i)
        return i + 1

    def _pose_shifts(self, pose: Pose) -> np.ndarray:
        """A pose's shifts as this film stores them: zero where the figure does not translate."""
        out = pose.shift_array() * self.skeleton.translating[:, None]
        return out

    def copy_frame(self, source: int, target: int) -> None:
        """Frame ``target`` becomes a copy of frame ``source`` (target may be one past the end),
        its key marks with it."""
        pose = self.load_frame(source)
        s = self._index(source)
        key, joints = self.is_key(source), self.joint_keys[s].copy()
        self._index(target, allow_end=True)
        t = self.save_frame(pose, target, key) - 1
        self.joint_keys[t] = joints & ~self.keys[t]

    def delete_frames(self, first: int, last: int | None = None) -> None:
        """Delete frames ``first`` to ``last`` inclusive (a single frame if ``last`` is None)."""
        a = self._index(first)
        b = self._index(last if last is not None else first)
        if b < a:
            raise FrameNumberError(f"cannot delete frames {first} to {last}: the range is reversed")
        sel = np.r_[0:a, b + 1 : len(self)]
        for name, value in self._columns().items():
            setattr(self, name, value[sel])
        self._shift_stale(a, -(b - a + 1))
        self._shift_layers(a, -(b - a + 1))
        self._shift_pins(a, -(b - a + 1))
        self.mark(a, a)

    def set_key(self, number: int, key: bool = True) -> None:
        i = self._index(number)
        self.keys[i] = key
        self.joint_keys[i] = False
        self.baked[i] = False
        self.mark(i)

    def take(self, rows, keys=None) -> "Film":
        """A film of the frames at 0-based ``rows`` (an index array or slice; repeats allowed),
        with their shifts and settings; ``keys`` replaces their key marks when given (a frame
        made an inbetween by it is evaluated, not baked)."""
        rows = np.arange(len(self))[rows] if isinstance(rows, slice) else np.asarray(rows, int).reshape(-1)
        cols = {name: value[rows] for name, value in self._columns().items()}
        if keys is not None:
            cols["keys"] = np.broadcast_to(np.asarray(keys, bool), rows.shape).copy()
            cols["joint_keys"] = cols["joint_keys"] & ~cols["keys"][:, None]
            cols["baked"] = cols["baked"] & ~cols["keys"]
            cols["baked"][~cols["keys"] & self.keys[rows]] = False
        return self._with(cols)

    def joined(self, *parts: "Film") -> "Film":
        """This film's settings (figure, fps, inbetweening) with the frames of ``parts`` one
        after another."""
        parts = tuple(p for p in parts if len(p)) or (self.take([]),)
        cols = {name: np.concatenate([getattr(p, name) for p in parts]) for name in self.PER_FRAME}
        if self.shifts is not None:
            cols["shifts"] = np.concatenate(
                [p.shifts if p.shifts is not None else np.zeros(p.angles.shape) for p in parts]
            )
        if self.layers:  # a part without layers is its own base; the layers go over them all
            cols["base_roots"] = np.concatenate([p.base_roots if p.layers else p.roots for p in parts])
            cols["base_angles"] = np.concatenate([p.base_angles if p.layers else p.angles for p in parts])
            from aohm.model.layer_blend import recompose_spans

            return recompose_spans(self._with(cols))
        return self._with(cols)

    def put_rows(self, start: int, part: "Film") -> None:
        """Frames ``start``.. become ``part``'s frames, every per-frame array with them (an undo
        putting back what an edit changed); the count of frames stays."""
        end = start + len(part)
        if not 0 <= start <= end <= len(self):
            raise ValueError(f"frames {start + 1}-{end} are not all in a film of {len(self)}")
        mine, theirs = self._columns(), part._columns()
        for name, value in mine.items():
            value[start:end] = theirs[name]

    def frames(self, numbers) -> "Film":
        return self.take([self._index(n) for n in numbers])
