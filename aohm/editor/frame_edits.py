"""Frame edits (thesis Appendix B): SAVE-FRAME, INSERT-FRAME, COPY-FRAME, DELETE-FRAME, key
marks (a whole key, joints' own keys), the frame rate, copying a run of frames and retiming
keys. Each is a film edit (``aohm.editor.film_edit``)."""

from __future__ import annotations

import numpy as np

from aohm.editor.film_edit import FilmEdit, _frame_and_pose
from aohm.editor.session import Session, count_of
from aohm.errors import AohmError
from aohm.interp import live
from aohm.io.bounds import FPS_RANGE, fps_ok
from aohm.model.film import Film


class SaveFrame(FilmEdit):
    """SAVE-FRAME: store the pose as a new frame after the last one, or as frame ``number``."""

    def __init__(self, session: Session, number: int | None = None, key: bool = True):
        self.number, self.key = number, key
        where = f"frame {number}" if number else f"frame {len(session.film) + 1}"
        super().__init__(session, f"save frame as {where}")

    def _make(self, snap):
        n = snap.film.save_frame(snap.pose, self.number, self.key)
        snap.current = n
        return snap


class InsertFrame(FilmEdit):
    """INSERT: the pose becomes frame ``number``; later frames move up by one."""

    def __init__(self, session: Session, number: int, key: bool = True):
        self.number, self.key = number, key
        super().__init__(session, f"insert frame {number}")

    def _make(self, snap):
        snap.current = snap.film.insert_frame(snap.pose, self.number, self.key)
        return snap


class CopyFrame(FilmEdit):
    """COPY: frame ``target`` becomes a copy of frame ``source``."""

    def __init__(self, session: Session, source: int, target: int):
        self.source, self.target = source, target
        super().__init__(session, f"copy frame {source} to {target}")

    def _make(self, snap):
        snap.film.copy_frame(self.source, self.target)
        snap.current, snap.pose = self.target, snap.film.load_frame(self.target)
        return snap


class DeleteFrames(FilmEdit):
    """DELETE: remove frames ``first`` to ``last``."""

    def __init__(self, session: Session, first: int, last: int | None = None):
        self.first, self.last = first, last
        what = f"frames {first} to {last}" if last is not None and last != first else f"frame {first}"
        super().__init__(session, f"delete {what}")

    def _make(self, snap):
        snap.film.delete_frames(self.first, self.last)
        snap.current, snap.pose = _frame_and_pose(snap.film, self.first, snap.pose)
        return snap


class SetKey(FilmEdit):
    """Mark frame ``number`` as a key-frame or as an inbetween."""

    def __init__(self, session: Session, number: int, key: bool = True):
        self.number, self.key = number, key
        super().__init__(session, f"{'mark' if key else 'unmark'} frame {number} as key-frame")

    def _make(self, snap):
        snap.film.set_key(self.number, self.key)
        return snap


class KeyJoints(FilmEdit):
    """Key only some joints at frame ``number``, as they are now (or take their keys away with
    ``remove``): they follow their own keys, the others theirs."""

    def __init__(self, session: Session, number: int, joints, remove: bool = False):
        film = session.film
        film.load_frame(number)  # FrameNumberError first
        self.number, self.joints, self.remove = int(number), [session._joint(j) for j in joints], remove
        if not remove and film.keys[number - 1]:
            raise AohmError(f"frame {number} is a whole key already: every joint is keyed there")
        names = ", ".join(session.skeleton.names[j] for j in self.joints)
        super().__init__(session, f"{'unkey' if remove else 'key'} {names} at frame {number}")

    def _make(self, snap):
        if self.remove:
            snap.film.unkey(self.number, self.joints)
        else:
            snap.film.key_joints(self.number, self.joints)
        return snap


class SetFrameRate(FilmEdit):
    """The film's frames per second (playback, export, BVH Frame Time)."""

    def __init__(self, session: Session, fps: float):
        fps = float(fps)
        if not fps_ok(fps):  # what the film's readers take (aohm.io.bounds)
            raise AohmError(f"the frame rate must be {FPS_RANGE}, not {fps:g}")
        self.fps = fps
        super().__init__(session, f"frame rate {fps:g} fps")

    def _make(self, snap):
        snap.film.fps = self.fps
        return snap


class CopyFrames(FilmEdit):
    """COPY of a selected range: copies of frames ``first`` to ``last`` (keys stay keys) are
    inserted so that the first copy becomes frame ``to``."""

    def __init__(self, session: Session, first: int, last: int, to: int):
        self.first, self.last, self.to = int(min(first, last)), int(max(first, last)), int(to)
        n = len(session.film)
        if not (1 <= self.first <= self.last <= n) or not 1 <= self.to <= n + 1:
            raise AohmError(f"copy frames {self.first}–{self.last} to {self.to}: the film has frames 1 to {n}")
        super().__init__(session, f"copy frames {self.first}–{self.last} to {self.to}")

    def _make(self, snap):
        f = snap.film
        sl, at = slice(self.first - 1, self.last), self.to - 1
        snap.film = f.joined(f.take(slice(0, at)), f.take(sl), f.take(slice(at, None)))
        # the copies keep their own inbetweens; the gaps where they meet the film follow
        snap.film.mark(at, at, unbake=False)
        snap.film.mark(at + self.last - self.first + 1, at + self.last - self.first + 1, unbake=False)
        snap.current, snap.pose = _frame_and_pose(snap.film, self.to, snap.pose)
        return snap


class RetimeKeys(FilmEdit):
    """Move key-frames in time (the timeline's key drag): the run of consecutive keys ``keys``
    (one or more, with the frames between them) shifts by ``delta`` frames. The gaps on either
    side are re-timed: their inbetweens follow the keys at the new count (and the gaps the keys'
    tangents reach), as every key edit's do.
    Before the first key the lead-in holds its pose (moved later) or is cut (moved earlier);
    after the last key the tail follows it. A key cannot pass its neighbour: the shift stops
    one frame short of it."""

    def __init__(self, session: Session, keys, delta: int):
        film = session.film
        ks = sorted({int(k) for k in keys})
        if not ks or any(not (1 <= k <= len(film)) or not film.is_key(k) for k in ks):
            raise AohmError("drag a key-frame (◆) to retime it")
        all_keys = film.key_numbers
        i0, i1 = all_keys.index(ks[0]), all_keys.index(ks[-1])
        if all_keys[i0 : i1 + 1] != ks:
            raise AohmError("the keys to move must be consecutive key-frames")
        self.prev = all_keys[i0 - 1] if i0 > 0 else None
        self.next = all_keys[i1 + 1] if i1 + 1 < len(all_keys) else None
        delta = int(delta)
        delta = max(delta, (self.prev + 1 if self.prev else 1) - ks[0])
        if self.next is not None:
            delta = min(delta, self.next - 1 - ks[-1])
        if delta == 0:
            raise AohmError("the key-frame cannot move there: it would pass its neighbour")
        self.keys, self.delta = ks, delta
        what = f"key-frame {ks[0]}" if len(ks) == 1 else f"key-frames {ks[0]}–{ks[-1]}"
        super().__init__(
            session, f"move {what} {'later' if delta > 0 else 'earlier'} by {count_of(abs(delta), 'frame')}"
        )

    @staticmethod
    def _gap(film: Film, a: int, b: int, n: int):
        """n inbetweens between 0-based frames a and b (keys), to be evaluated: until the edit
        settles they hold key a's pose."""
        return film.take([a] * max(n, 0), keys=False)

    def _make(self, snap):
        f, d = snap.film, self.delta
        a, b = self.keys[0] - 1, self.keys[-1] - 1  # 0-based: the moved run
        parts = []
        if self.prev is None:
            parts.append(f.take(slice(0, max(a + min(d, 0), 0))))
            if d > 0:  # the lead-in holds the first key's pose until it comes
                parts.append(f.take([a] * d, keys=False))
        else:
            p = self.prev - 1
            parts.append(f.take(slice(0, p + 1)))
            parts.append(self._gap(f, p, a, a - p - 1 + d))
        parts.append(f.take(slice(a, b + 1)))
        if self.next is None:
            parts.append(f.take(slice(b + 1, None)))
        else:
            q = self.next - 1
            parts.append(self._gap(f, b, q, q - b - 1 - d))
            parts.append(f.take(slice(q, None)))
        film = f.joined(*parts)
        # a joint's own keys in the retimed gaps keep their place in them (a third of the way
        # through stays a third of the way through)
        if self.prev is not None:
            live.carry_joint_keys(f, np.array([self.prev - 1, a]), film, np.array([self.prev - 1, a + d]))
        if self.next is not None:
            live.carry_joint_keys(f, np.array([b, self.next - 1]), film, np.array([b + d, self.next - 1]))
        # the retimed gaps follow their keys at the new spacing (and the gaps their tangents reach)
        if self.prev is not None:
            film.mark(self.prev, a + d)
        if self.next is not None:
            film.mark(b + d + 1, self.next - 1)
        if film.layers or film.pins:
            # the layers' ranges and keys and the pins' ranges follow the keys they lie between
            from aohm.interp.layers import set_layers
            from aohm.interp.pins import set_pins
            from aohm.model.layers import retimed as retimed_layers
            from aohm.model.pins import retimed as retimed_pins

            old, new = np.flatnonzero(f.keys), np.flatnonzero(film.keys)
            live.settle(film)
            if film.layers:
                set_layers(film, retimed_layers(film.layers, old, new, len(film)))
            if film.pins:
                set_pins(film, retimed_pins(film.pins, old, new, len(film)))
            live.settle(film)
        snap.film = film
        cur = snap.current
        if cur is not None and self.keys[0] <= cur <= self.keys[-1]:
            cur += d
        snap.current, snap.pose = _frame_and_pose(film, cur, snap.pose)
        return snap
