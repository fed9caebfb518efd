"""Pins held by limb reach, after the inbetweens and the layers (the pins are ``aohm.model.pins``).

For each pin, over the frames it reaches, the pinned joint's goal is its pin point (its range)
or the ease between where the frames put it and the point (the blend); the limb is moved so the
joint lands there:

- the end of an arm or a leg (a wrist, an ankle: the limbs stage 2 holds, ``aohm.interp.contacts``)
  by the analytic reach of thesis section 3.2.1 (``aohm.interp.stage_two.hold.reach_limb``: the knee or
  elbow keeps the side it bends towards, the solved states inside the joint limits); where the
  goal is out of reach the joint goes as far towards it as the limb allows (a bisection along
  the line from where it was, every step the same reach);
- any other joint by ``aohm.kinematics.positioning.position_joint`` (least squares where no
  closed form applies), best effort, inside the limits.

Keys hold their pins too (:func:`hold_keys`, at the edit, by ``aohm.interp.live.settle``): the
key is the pose the animator sees, so a pelvis dragged at a key leaves the pinned feet where they
are. :func:`misses` says where a pin is not held and by how much (``aohm check``, ``aohm pin``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.interp.contacts import contacts
from aohm.interp.legs import leg_pose
from aohm.interp.stage_two.hold import reach_limb
from aohm.interp.stage_two.terms import ALREADY_THERE
from aohm.kinematics.fk import forward
from aohm.model.pins import span_mask

#: A pinned joint further than this (cm) from its point is a pin not held.
PIN_TOLERANCE = 0.01
#: Bisection steps towards a goal out of reach (the last reachable fraction to 2⁻¹² of the way).
REACH_STEPS = 12


@dataclass(frozen=True)
class Miss:
    """A run of frames where a pin is not held: 1-based ``first``..``last``, ``worst`` cm off."""

    pin: int  # index in film.pins
    joint: str
    first: int
    last: int
    worst: float

    def words(self) -> str:
        frames = f"frame {self.first}" if self.first == self.last else f"frames {self.first}-{self.last}"
        return f"pin {self.joint}: {frames} cannot hold it, up to {self.worst:.3g} cm from its point"


def limb_of_pin(skeleton, joint: int):
    """The arm or leg (``aohm.interp.legs.Leg``) whose end joint is ``joint``, or None."""
    for c in contacts(skeleton):
        if c.limb.end == joint:
            return c.limb
    return None


def pinned_rows(film, pin, rows=None, keys: bool = False) -> np.ndarray:
    """0-based frames the pin changes: in its span (and in ``rows`` when given), the keys
    (``keys`` True) or the frames that are not whole keys (baked ones included: a planned walk's
    or a capture's frames are held as they are stored)."""
    n = len(film)
    a, b = pin.span
    r = np.arange(max(a, 0), max(min(b, n), 0))
    if rows is not None:
        rows = np.asarray(rows, int).reshape(-1)
        r = np.unique(rows[(rows >= r[0]) & (rows <= r[-1])]) if len(r) else r
    return r[film.keys[r]] if keys else r[~film.keys[r]]


def _positions(film, rows, j, limb=None):
    """World positions (R, 3) of joint ``j`` at frames ``rows``; with ``limb`` (whose end is j)
    by the forward kinematics of its chain alone (a leg is 5 of the figure's joints)."""
    sh = None if film.shifts is None else film.shifts[rows]
    if limb is not None:
        return leg_pose(film.skeleton, limb, film.roots[rows], film.angles[rows], sh).positions[:, limb.at(j)]
    return forward(film.skeleton, film.roots[rows], film.angles[rows], sh).positions[:, j]


def hold_pin(film, pin, rows: np.ndarray) -> None:
    """Move the pinned limb at frames ``rows`` (0-based) so the joint lands on its goal, in place."""
    if not len(rows):
        return
    sk = film.skeleton
    j = sk.index[pin.joint]
    limb = limb_of_pin(sk, j)
    now = _positions(film, rows, j, limb)
    w = pin.weight(rows)
    goals = now + w[:, None] * (pin.point - now)
    todo = np.linalg.norm(goals - now, axis=-1) > ALREADY_THERE  # a frame on its goal is left as it is
    if not todo.all():
        rows, now, goals = rows[todo], now[todo], goals[todo]
        if not len(rows):
            return
    if limb is None:
        _hold_otherwise(film, j, rows, goals)
        return
    shifts = film.shifts
    reach_limb(sk, film.roots, film.angles, rows, limb, goals, shifts=shifts)
    got = _positions(film, rows, j, limb)
    short = np.linalg.norm(got - goals, axis=-1) > PIN_TOLERANCE * 0.5
    if short.any():
        _as_far_as_it_goes(film, limb, j, rows[short], now[short], goals[short])


def _as_far_as_it_goes(film, limb, j, rows, start, goals) -> None:
    """Goals out of reach: the joint as far along the line from ``start`` to its goal as the limb
    reaches (bisection on the fraction; the limb solved once more at the last one reached)."""
    sk = film.skeleton
    lo, hi = np.zeros(len(rows)), np.ones(len(rows))
    base = film.angles[rows].copy()
    roots = film.roots[rows]
    sh = None if film.shifts is None else film.shifts[rows]
    local = np.arange(len(rows))
    for _ in range(REACH_STEPS):
        mid = 0.5 * (lo + hi)
        g = start + mid[:, None] * (goals - start)
        trial = base.copy()
        reach_limb(sk, roots, trial, local, limb, g, shifts=sh)
        ok = (
            np.linalg.norm(leg_pose(sk, limb, roots, trial, sh).positions[:, limb.at(j)] - g, axis=-1)
            <= PIN_TOLERANCE * 0.5
        )
        lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
    g = start + lo[:, None] * (goals - start)
    trial = base.copy()
    reach_limb(sk, roots, trial, local, limb, g, shifts=sh)
    film.angles[rows] = trial


def _hold_otherwise(film, j, rows, goals) -> None:
    """A joint that ends no arm or leg: the positioning of the joint panel, frame by frame."""
    from aohm.kinematics.positioning import position_joint
    from aohm.model.pose import Pose

    sk = film.skeleton
    name = sk.names[j]
    for r, g in zip(rows, goals):
        sh = None if film.shifts is None else film.shifts[r].copy()
        pose = Pose(film.roots[r].copy(), film.angles[r].copy(), sh)
        got = position_joint(sk, pose, name, g, best_effort=True)
        film.roots[r], film.angles[r] = got.pose.root, got.pose.angles


def hold(film, rows=None, keys: bool = False) -> None:
    """Every pin at the frames it reaches (within ``rows`` when given): the frames that are not
    whole keys, or (``keys``) the whole keys. In place; pins act in their order."""
    for pin in film.pins or ():
        if not pin.release:
            hold_pin(film, pin, pinned_rows(film, pin, rows, keys))


def stale_rows(film) -> np.ndarray:
    """0-based frames the film's stale marks name."""
    n = len(film)
    mask = np.zeros(n, bool)
    for lo, hi, _ in film.stale or ():
        mask[max(lo, 0) : min(hi, n)] = True
    return np.flatnonzero(mask)


def hold_keys(film) -> np.ndarray:
    """The stale keys inside a pin's reach hold their pins (in place); returns those frames."""
    rows = stale_rows(film)
    if not len(rows):
        return rows
    rows = rows[span_mask([p for p in film.pins if not p.release], len(film))[rows]]
    if len(rows):
        hold(film, rows, keys=True)
    return rows


def misses(film, tolerance: float = PIN_TOLERANCE) -> list[Miss]:
    """Where each pin is not held over its range (its blend aside): runs of frames, the worst
    distance in each."""
    out = []
    sk = film.skeleton
    for p, pin in enumerate(film.pins or ()):
        if pin.release:
            continue
        n = len(film)
        rows = np.arange(max(pin.first - 1, 0), min(pin.last, n))
        if not len(rows):
            continue
        d = np.linalg.norm(_positions(film, rows, sk.index[pin.joint]) - pin.point, axis=-1)
        bad = d > tolerance
        if not bad.any():
            continue
        edges = np.flatnonzero(np.diff(np.r_[0, bad.astype(int), 0]))
        for a, b in zip(edges[::2], edges[1::2]):
            out.append(Miss(p, pin.joint, int(rows[a]) + 1, int(rows[b - 1]) + 1, float(d[a:b].max())))
    return out


def set_pins(film, pins) -> None:
    """The film's pins become ``pins``, in place; the frames the old and the new pins reach are
    marked for :func:`aohm.interp.live.settle` (the keys among them hold the new pins there).
    Baked frames stay baked (kept as stored, not evaluated from the keys): the pin is held on
    them as they are, and a pin taken off leaves them, like the keys that held it, as it left
    them (undo gives them back)."""
    old = film.pins
    film.pins = tuple(pins) or None
    n = len(film)
    reach = span_mask(old, n) | span_mask(film.pins, n)
    edges = np.flatnonzero(np.diff(np.r_[0, reach.astype(int), 0]))
    for a, b in zip(edges[::2], edges[1::2]):
        film.mark(int(a), int(b), unbake=False)


def released(film, key_rows: np.ndarray) -> np.ndarray | None:
    """(gaps, contacts) bool for the gaps between 0-based keys ``key_rows``: the contacts of
    ``aohm.interp.contacts`` the film's releases let go there (a release covering the whole
    gap, from its first key to its second). None when none."""
    rel = [p for p in film.pins or () if p.release]
    key_rows = np.asarray(key_rows, int)
    if not rel or len(key_rows) < 2:
        return None
    cands = contacts(film.skeleton)
    out = np.zeros((len(key_rows) - 1, len(cands)), bool)
    a, b = key_rows[:-1], key_rows[1:]
    for pin in rel:
        j = film.skeleton.index[pin.joint]
        for c, cand in enumerate(cands):
            if cand.limb.end == j:
                out[:, c] |= (a >= pin.first - 1) & (b <= pin.last - 1)
    return out if out.any() else None


def automatic_contacts(film) -> list[tuple[int, int, str, int]]:
    """Stage 2's contacts: per gap whose keys hold a hand or a foot within the film's tolerance,
    (first key, second key) 1-based, the contact's name and the joint that ends its limb — with
    the film's releases and the baked gaps (kept as stored) taken out. Nothing when stage 2 is off."""
    from aohm.interp.contacts import held

    s = film.inbetweening
    kf = np.flatnonzero(film.keys)
    if not s.stage2 or len(kf) < 2:
        return []
    sk = film.skeleton
    sh = None if film.shifts is None else film.shifts[kf]
    eff = forward(sk, film.roots[kf], film.angles[kf], sh).effectors
    cands = contacts(sk)
    hold = held(eff, cands, s.contact)
    rel = released(film, kf)
    if rel is not None:
        hold &= ~rel
    baked = np.array([film.baked[a + 1 : b].all() and b > a + 1 for a, b in zip(kf[:-1], kf[1:])], bool)
    hold &= ~baked[:, None]  # a baked gap's frames are kept as stored: nothing holds there
    g, c = np.nonzero(hold)
    return [(int(kf[i]) + 1, int(kf[i + 1]) + 1, cands[k].name, int(cands[k].limb.end)) for i, k in zip(g, c)]


def carry(film, made):
    """``made``, a film inbetweened again from ``film``'s keys (INTER-POL), with ``film``'s layers
    and pins over it: their ranges (and the layers' keys) follow the keys as they were respaced
    (``aohm.model.layers.retimed``, ``aohm.model.pins.retimed``); the keys and inbetweens hold
    the pins."""
    from aohm.interp import live  # (live imports this module where a film has pins)

    if not film.pins and not film.layers:
        return made
    old, new = np.flatnonzero(film.keys), np.flatnonzero(made.keys)
    if film.layers and len(old) == len(new) and not np.array_equal(old, new):
        from aohm.interp.layers import set_layers
        from aohm.model.layers import retimed as retimed_layers

        live.settle(made)
        set_layers(made, retimed_layers(film.layers, old, new, len(made)))
    if not film.pins:
        return made
    from aohm.model.pins import retimed

    made.pins = retimed(film.pins, old, new, len(made))
    hold(made, keys=True)
    return live.evaluate(made)


def settle(film, joints, before, plain, reach):
    """``aohm.interp.live.settle`` of a film with pins: the stale keys inside a pin hold it, the
    inbetweens are evaluated by ``plain`` (live's settle without the pins), the pins are held
    over the frames written. Returns the frames (start, stop) that may have changed, or None."""
    if joints is not None:
        a, b = reach(film)
        if span_mask(film.pins, len(film))[a:b].any():
            joints = None  # stage 1 of some joints alone would leave the pinned limbs behind
    held = hold_keys(film)
    got = plain(film, joints, before)
    spans = [] if got is None else [got]
    if got is not None:
        hold(film, np.arange(*got))
    if len(held):
        spans.append((int(held[0]), int(held[-1]) + 1))
    if not spans:
        return None
    return min(s[0] for s in spans), max(s[1] for s in spans)
