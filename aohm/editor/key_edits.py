"""Edits of keys as a curve editor and a dope sheet make them: a key's tangent type, a gap's
ease, and keys moved, scaled or copied in time (whole-pose keys and joints' own keys alike).

Each is a film edit (``commands.FilmEdit``): one undo step that keeps only the frames it
changed, after which the film settles — the inbetweens the changed keys reach are evaluated
again (``aohm.interp.live``), so frames and keys agree. Frame numbers are 1-based, as the
animator counts.

A key in the dope sheet is ``(frame, joint)``: ``joint`` None for a whole-pose key (the
summary row, thesis section 3.2.2's key-frame), a joint's index for that joint's own key or
its part of a whole key. Moving a joint's part of a whole key gives that joint a key of its
own at the new frame and leaves the whole key keying the other joints.
"""

from __future__ import annotations

import numpy as np

from aohm.editor.film_edit import FilmEdit, _frame_and_pose
from aohm.editor.session import Session, count_of
from aohm.errors import AohmError
from aohm.model.film import Film
from aohm.model.gaps import TANGENTS


def _key_frames(film: Film, frames) -> list[int]:
    """0-based frames of ``frames`` (1-based), each a key (whole or a joint's own)."""
    keyed = film.keys | film.joint_keys.any(axis=1)
    out = []
    for f in sorted({int(f) for f in frames}):
        if not 1 <= f <= len(film) or not keyed[f - 1]:
            raise AohmError(f"frame {f} is not a key-frame: a tangent belongs to a key")
        out.append(f - 1)
    if not out:
        raise AohmError("choose a key-frame first")
    return out


class SetTangent(FilmEdit):
    """The tangent type of keys (``aohm.model.gaps.TANGENTS``): how the curve leaves and
    enters them, or, for linear and stepped, how the gap each one starts goes."""

    def __init__(self, session: Session, frames, tangent: str):
        if tangent not in TANGENTS:
            raise AohmError(f"unknown tangent {tangent!r}: expected one of {', '.join(TANGENTS)}")
        self.rows, self.tangent = _key_frames(session.film, frames), tangent
        what = f"key-frame {self.rows[0] + 1}" if len(self.rows) == 1 else count_of(len(self.rows), "key-frame")
        super().__init__(session, f"{tangent} tangent at {what}")

    def _make(self, snap):
        film = snap.film
        film.tangent[self.rows] = TANGENTS.index(self.tangent)
        for i in self.rows:
            film.mark(i)
        return snap


class SetEase(FilmEdit):
    """The ease in and out of the gap that key ``frame`` starts (fractions of the gap, each
    ≥ 0, together at most 1: ``aohm.interp.ease``)."""

    def __init__(self, session: Session, frame: int, ease_in: float, ease_out: float):
        film = session.film
        (self.row,) = _key_frames(film, [frame])
        e = np.array([ease_in, ease_out], float)
        if not (np.isfinite(e).all() and (e >= 0).all() and e.sum() <= 1 + 1e-12):
            raise AohmError("ease in and ease out are fractions of the gap, each 0 or more, together at most 1")
        self.ease = e
        super().__init__(session, f"ease {e[0]:.2f} in, {e[1]:.2f} out after key-frame {frame}")

    def _make(self, snap):
        snap.film.ease[self.row] = self.ease
        snap.film.mark(self.row)
        return snap


class SetTension(FilmEdit):
    """A key's tension (Kochanek–Bartels, in [-1, 1]): how long its tangent is — 1 none, 0 the
    Catmull-Rom length, −1 twice it. The handle of a free key in the curve editor sets it."""

    def __init__(self, session: Session, frame: int, tension: float):
        (self.row,) = _key_frames(session.film, [frame])
        t = float(tension)
        if not (np.isfinite(t) and -1.0 <= t <= 1.0):
            raise AohmError(f"tension is a number in [-1, 1], not {tension!r}")
        self.tension = t
        super().__init__(session, f"tension {t:.2f} at key-frame {frame}")

    def _make(self, snap):
        snap.film.tcb[self.row, 0] = self.tension
        snap.film.mark(self.row)
        return snap


def _keys_of(film: Film, keys) -> list[tuple[int, int | None]]:
    """The keys named, 0-based frames, each checked to be a key of the film."""
    out = set()
    for frame, joint in keys:
        f = int(frame) - 1
        if not 0 <= f < len(film):
            raise AohmError(f"frame {frame} does not exist: the film has frames 1 to {len(film)}")
        if joint is None:
            if not film.keys[f]:
                raise AohmError(f"frame {frame} is not a whole-pose key-frame")
        elif not (film.keys[f] or film.joint_keys[f, int(joint)]):
            raise AohmError(f"{film.skeleton.names[int(joint)]} has no key at frame {frame}")
        out.add((f, None if joint is None else int(joint)))
    if not out:
        raise AohmError("select keys first")
    return sorted(out, key=lambda k: (k[0], -1 if k[1] is None else k[1]))


class RetimeSelectedKeys(FilmEdit):
    """Keys of the dope sheet moved to new frames: by ``delta`` frames (move), or about frame
    ``pivot`` by ``factor`` (scale: frame → pivot + (frame − pivot) · factor, rounded); with
    ``copy`` the keys stay where they are and copies land at the new frames.

    A whole-pose key takes its frame's every setting (its pose, tension, tangent, the gap it
    starts) to the new frame; a joint's key takes that joint's values. The frames a key leaves
    become inbetweens, evaluated from the keys. A key may not land on frame 0 or before, nor two
    whole keys on one frame; past the last frame the film grows (the tail holds the last key).
    A key dropped on a whole key's frame sets that joint's value there."""

    def __init__(
        self,
        session: Session,
        keys,
        delta: int = 0,
        *,
        pivot: int | None = None,
        factor: float | None = None,
        copy: bool = False,
    ):
        film = session.film
        if film.layers:
            raise AohmError("keys under animation layers are moved on the timeline, not in the dope sheet")
        self.keys = _keys_of(film, keys)
        frames = np.array([f for f, _ in self.keys])
        if factor is not None:
            p = (int(pivot) - 1) if pivot is not None else int(frames.min())
            if not (np.isfinite(factor) and factor > 0):
                raise AohmError("scale keys by a factor above 0")
            to = p + np.rint((frames - p) * float(factor)).astype(int)
        else:
            to = frames + int(delta)
        if (to < 0).any():
            raise AohmError(f"the keys would go before frame 1 (the first would land on frame {int(to.min()) + 1})")
        whole = [t for (f, j), t in zip(self.keys, to.tolist()) if j is None]
        if len(set(whole)) < len(whole):
            raise AohmError("two whole-pose keys would land on one frame: scale them less")
        if (to == frames).all():
            raise AohmError("the keys are already there" if not copy else "the copies would land on the keys")
        self.to = to.tolist()
        self.copy = copy
        n = len(self.keys)
        what = count_of(n, "key")
        if copy:
            label = f"copy {what}"
        elif factor is not None:
            label = f"scale {what} by {float(factor):.3g}"
        else:
            label = f"move {what} {'later' if delta > 0 else 'earlier'} by {count_of(abs(int(delta)), 'frame')}"
        self.moved_whole = sorted({f for f, j in self.keys if j is None})
        super().__init__(session, label)

    def _make(self, snap):
        film = snap.film
        grow = max(self.to) + 1 - len(film)
        if grow > 0:  # the tail after the last frame: inbetweens, holding the last key at settle
            old = len(film)
            film = film.joined(film, film.take([old - 1] * grow, keys=False))
            film.joint_keys[old:] = False
            film.baked[old:] = False
        rows = film.take([f for f, _ in self.keys])  # what each key carries, before any change
        if not self.copy:
            for f, j in self.keys:
                if j is None:
                    film.keys[f] = False
                    film.joint_keys[f] = False
                elif film.keys[f]:  # a joint's part of a whole key moves away
                    if f not in self.moved_whole:
                        film.keys[f] = False
                        film.joint_keys[f] = True
                        film.joint_keys[f, j] = False
                else:
                    film.joint_keys[f, j] = False
                film.baked[f] = False
                film.mark(f)
        for k, ((_, j), t) in enumerate(zip(self.keys, self.to)):
            one = rows.take([k])
            if j is None:
                film.put_rows(t, one)
            else:
                film.angles[t, j] = one.angles[0, j]
                if j == 0:  # the root's translation goes with the root joint
                    film.roots[t] = one.roots[0]
                if film.shifts is not None:
                    film.shifts[t, j] = one.shifts[0, j]
                if not film.keys[t]:
                    if not film.joint_keys[t].any():  # the frame's settings: the key's own
                        film.tcb[t], film.tangent[t] = one.tcb[0], one.tangent[0]
                    film.joint_keys[t, j] = True
            film.baked[t] = False
            film.mark(t)
        snap.film = film
        snap.current, snap.pose = _frame_and_pose(film, snap.current, snap.pose)
        return snap

    def landed(self) -> list[tuple[int, int | None]]:
        """The keys where the edit put them (1-based frames), for the dope sheet's selection."""
        return [(t + 1, j) for (_, j), t in zip(self.keys, self.to)]
