"""A motion lint: what an animator would not keep in a film's inbetweens (``aohm check``).

Per gap between two key-frames, from the world positions and rotations of every frame (the
measures of docs/measures.md, as an animator would judge the film):

* **limit** — an inbetween state outside its joint's limits;
* **slide** — a held contact (a hand or a foot within the tolerance at both keys) further than
  ``slide_limit`` (0.5 cm) from the line between its two key positions;
* **floor** — a foot point (the ankle joint or the foot's end) below the floor by more than
  ``floor_margin`` (0.5 cm): the real floor, whatever the keys do (a key under the floor is
  flagged itself, and the inbetweens beside it are under the floor too);
* **float** — where both keys have a foot on the floor (within the tolerance), a frame in
  which no foot is;
* **cross** — where both keys have the left foot on the figure's left of the right one (along
  the root's own x axis; ankles and knees), a frame where it is on the right;
* **drift** — two keys with equal world positions, and something moves between them;
* **spike** — a joint's angular speed jumping for one frame (a pop): more than 1.5× both
  neighbouring frames' and more than 3× the gap's median + 2°;
* **flight** — a flight whose centre of mass falls more than 10 % off gravity (its mean vertical
  acceleration, from the frame time), for flights of 4 frames or more, flagged in the gap where
  it starts. The flights are the film's gaps marked in the air and the stretches off the floor
  between a take-off and a landing whose lowest point rises 10 cm or more (``aohm.interp.flight``).

And per key-frame:

* **under** — the key's lowest point (any joint or end-effector) more than ``floor_margin``
  under the floor ("key 3: the feet are 43 cm under the floor");
* **balance** — a still key (a hold: equal to the key before or after it, or a film's only key)
  whose centre of mass's floor point is more than ``balance_margin`` (2 cm) outside its support
  polygon (``aohm.interp.balance``), or that stands on nothing.

Frames in reports are 1-based. Nothing here changes the film.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.interp.balance import contact_points, convex_hull, signed_distance, centre_of_mass
from aohm.interp.contacts import contacts
from aohm.interp.flight import G, JUDGED_FROM, flight_gaps, flights
from aohm.interp.legs import legs
from aohm.kinematics.fk import forward_film, local_rotations
from aohm.model.film import Film, frame_ranges
from aohm.model.pose import limit_mask
from aohm.policy import CONTACT_TOLERANCE

KINDS = ("limit", "slide", "floor", "float", "cross", "drift", "spike", "under", "balance", "flight")
SLIDE_LIMIT = 0.5
FLOOR_MARGIN = 0.5
#: A still key's centre of mass may be this far (cm) outside its support polygon.
BALANCE_MARGIN = 2.0
#: A flight's mean vertical acceleration may be this far (a fraction) from gravity.
FLIGHT_MARGIN = 0.10
#: Keys whose joints are all within this (cm) of each other count as identical.
SAME_POSITIONS = 1e-6
#: Movement between identical keys below this (cm, degrees) is rounding.
DRIFT_EPS = 1e-6
SPIKE_NEIGHBOURS = 1.5
SPIKE_MEDIAN = 3.0
SPIKE_FLOOR_DEG = 2.0
UP = 1
#: A key under the floor names this many of its points besides the feet.
NAMED_POINTS = 2


@dataclass
class Flag:
    kind: str
    frames: list[int]
    value: float
    unit: str
    what: str = ""  # e.g. the joint or contact concerned

    def as_dict(self) -> dict:
        return {
            "kind": self.kind,
            "frames": list(self.frames),
            "value": self.value,
            "unit": self.unit,
            "what": self.what,
        }


@dataclass
class GapCheck:
    keys: tuple[int, int]
    flags: list[Flag] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {"keys": list(self.keys), "flags": [f.as_dict() for f in self.flags]}


@dataclass
class KeyCheck:
    """What is wrong with one key-frame itself (``key``: its 1-based frame, ``number``: which key)."""

    key: int
    number: int
    flags: list[Flag] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {"frame": self.key, "key": self.number, "flags": [f.as_dict() for f in self.flags]}


@dataclass
class CheckReport:
    gaps: list[GapCheck]
    frames: int
    keys: list[KeyCheck] = field(default_factory=list)  # only the keys with something flagged

    @property
    def clean(self) -> bool:
        return not any(g.flags for g in self.gaps) and not any(k.flags for k in self.keys)

    @property
    def checks(self) -> list[GapCheck | KeyCheck]:
        """The gaps' checks, then the keys'."""
        return [*self.gaps, *self.keys]

    @property
    def flagged_frames(self) -> list[int]:
        return sorted({f for g in self.checks for fl in g.flags for f in fl.frames})

    def counts(self) -> dict[str, int]:
        """How many gaps (or, for a key's own flags, keys) carry each kind of flag."""
        out = dict.fromkeys(KINDS, 0)
        for g in self.checks:
            for kind in {f.kind for f in g.flags}:
                out[kind] += 1
        return out

    def as_dict(self) -> dict:
        return {
            "clean": self.clean,
            "frames": self.frames,
            "gaps": [g.as_dict() for g in self.gaps],
            "keys": [k.as_dict() for k in self.keys],
        }


def _segment_distance(p, a, b):
    """Distance of points p (N, 3) from the segments a–b (N, 3)."""
    ab = b - a
    den = np.sum(ab * ab, axis=-1)
    t = np.clip(np.sum((p - a) * ab, axis=-1) / np.where(den > 0, den, 1.0), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=-1)


def _turn_degrees(r0, r1):
    """Angles (degrees) of the rotations r0ᵀ r1 (..., 3, 3), from ‖r1 − r0‖ = 2√2 sin(angle/2):
    exact for small angles, where the trace's arccos loses half the digits."""
    chord = np.sqrt(np.sum((r1 - r0) ** 2, axis=(-2, -1))) / (2.0 * np.sqrt(2.0))
    return np.degrees(2.0 * np.arcsin(np.clip(chord, 0.0, 1.0)))


def check_film(
    film: Film,
    *,
    tolerance: float = CONTACT_TOLERANCE,
    floor: float | None = 0.0,
    slide_limit: float = SLIDE_LIMIT,
    floor_margin: float = FLOOR_MARGIN,
    balance_margin: float = BALANCE_MARGIN,
) -> CheckReport:
    """Lint every gap of ``film`` (see the module's docstring for the checks)."""
    sk = film.skeleton
    keys = np.flatnonzero(film.keys)
    report = CheckReport([], len(film))
    if not len(keys):
        return report
    posed = forward_film(film)
    if floor is not None:
        report.keys = _key_checks(sk, posed, keys, floor, floor_margin, balance_margin)
    if len(keys) < 2:
        return report
    inside = limit_mask(sk, film.angles)  # (F, J)
    local = local_rotations(sk, film.angles)  # (F, J, 3, 3)
    cands = contacts(sk)
    pair = legs(sk)
    feet_pts = None
    if pair is not None:
        pts = []
        for leg in pair:
            pts.append(np.stack([posed.positions[:, leg.end], posed.effectors[:, leg.effector]], axis=1))
        feet_pts = np.stack(pts, axis=1)  # (F, 2 legs, 2 points, 3)
        lowest = feet_pts[..., UP].min(axis=(1, 2))  # (F,)
    sides = _sides(sk, cands)
    for a, b in zip(keys[:-1], keys[1:]):
        gc = GapCheck((int(a) + 1, int(b) + 1))
        report.gaps.append(gc)
        inb = np.arange(a + 1, b)
        if not len(inb):
            continue
        num = lambda rows: [int(r) + 1 for r in rows]
        # limit
        bad = ~inside[inb]
        if bad.any():
            rows, joints = np.nonzero(bad)
            names = sorted({sk.names[j] for j in joints})
            gc.flags.append(Flag("limit", num(inb[np.unique(rows)]), float(len(rows)), "states", ", ".join(names)))
        # slide of held contacts
        for c in cands:
            pa, pb = posed.effectors[a, c.effector], posed.effectors[b, c.effector]
            if np.linalg.norm(pb - pa) > tolerance:
                continue
            d = _segment_distance(
                posed.effectors[inb, c.effector], np.broadcast_to(pa, (len(inb), 3)), np.broadcast_to(pb, (len(inb), 3))
            )
            if d.max() > slide_limit:
                gc.flags.append(Flag("slide", num(inb[d > slide_limit]), float(d.max()), "cm", c.name))
        if feet_pts is not None and floor is not None:
            # the real floor: inbetweens beside a key under the floor are under it too
            depth = floor - feet_pts[inb][..., UP].min(axis=(1, 2))
            if (depth > floor_margin).any():
                gc.flags.append(Flag("floor", num(inb[depth > floor_margin]), float(depth.max()), "cm", "feet"))
            if abs(lowest[a] - floor) <= tolerance and abs(lowest[b] - floor) <= tolerance:
                height = lowest[inb] - floor
                if (height > tolerance).any():
                    gc.flags.append(Flag("float", num(inb[height > tolerance]), float(height.max()), "cm", "feet"))
        if sides is not None:
            left, right = sides
            xaxis = posed.rotations[:, 0, :, 0]  # root's own x, world
            worst, frames = 0.0, set()
            for jl, jr in (
                (pair_joint(left, "end"), pair_joint(right, "end")),
                (pair_joint(left, "middle"), pair_joint(right, "middle")),
            ):
                s = np.sum((posed.positions[:, jl] - posed.positions[:, jr]) * xaxis, axis=-1)
                if s[a] > 0 and s[b] > 0:
                    crossed = s[inb] < 0
                    if crossed.any():
                        frames.update(num(inb[crossed]))
                        worst = max(worst, float(-s[inb].min()))
            if frames:
                gc.flags.append(Flag("cross", sorted(frames), worst, "cm", "legs"))
        # drift between identical keys
        pos_a = np.concatenate([posed.positions[a], posed.effectors[a]])
        pos_b = np.concatenate([posed.positions[b], posed.effectors[b]])
        if np.abs(pos_a - pos_b).max() <= SAME_POSITIONS:
            pos_i = np.concatenate([posed.positions[inb], posed.effectors[inb]], axis=1)
            move = np.linalg.norm(pos_i - pos_a, axis=-1).max(axis=1)
            turn = _turn_degrees(posed.rotations[a][None], posed.rotations[inb]).max(axis=1)
            moved = (move > DRIFT_EPS) | (turn > DRIFT_EPS)
            if moved.any():
                gc.flags.append(
                    Flag("drift", num(inb[moved]), float(move.max()), "cm", f"turns up to {turn.max():.3g}°")
                )
        # angular-speed spikes: speeds between consecutive frames a..b, per joint
        span = np.arange(a, b + 1)
        speed = _turn_degrees(local[span[:-1]], local[span[1:]])  # (b - a, J)
        if len(speed) >= 3:
            med = np.median(speed, axis=0)
            mid = speed[1:-1]
            nb = np.maximum(speed[:-2], speed[2:])
            spike = (mid > SPIKE_NEIGHBOURS * nb) & (mid > SPIKE_MEDIAN * med + SPIKE_FLOOR_DEG)
            if spike.any():
                rows, joints = np.nonzero(spike)
                gc.flags.append(
                    Flag(
                        "spike",
                        sorted({int(span[r + 1]) + 1 for r in rows}),
                        float(mid[spike].max()),
                        "°/frame",
                        ", ".join(sorted({sk.names[j] for j in joints})),
                    )
                )
    if floor is not None and np.isfinite(film.fps) and film.fps > 0:
        _flight_checks(sk, film, posed, keys, report, floor)
    return report


def _flight_checks(sk, film, posed, keys, report, floor) -> None:
    """The flights off gravity, each in the gap where it starts."""
    pts_low = np.minimum(posed.positions[..., UP].min(axis=1), posed.effectors[..., UP].min(axis=1))
    spans = flights(pts_low, floor)
    # the flights the film marks (its gaps in the air), however low they rise, in place of any
    # stretch off the floor found over them
    kf = np.flatnonzero(film.keys)
    marked = [(int(kf[g0]), int(kf[g1 + 1])) for g0, g1 in flight_gaps(film)]
    spans = sorted(marked + [(a, b) for a, b in spans if not any(a < d and c < b for c, d in marked)])
    if not spans:
        return
    y = centre_of_mass(sk, posed)[:, UP]
    dt = 1.0 / film.fps
    for a, b in spans:
        if b - a < JUDGED_FROM:
            continue
        acc = float(np.mean(y[a : b - 1] - 2.0 * y[a + 1 : b] + y[a + 2 : b + 1]) / dt**2)
        off = abs(acc + G) / G
        if off > FLIGHT_MARGIN:
            g = (
                int(np.clip(np.searchsorted(keys, a + 1, side="right") - 1, 0, len(report.gaps) - 1))
                if report.gaps
                else None
            )
            if g is None:
                continue
            report.gaps[g].flags.append(Flag("flight", list(range(a + 2, b + 1)), off * 100.0, "%", f"{acc:.0f} cm/s²"))


def _key_checks(sk, posed, keys, floor: float, margin: float, balance_margin: float) -> list[KeyCheck]:
    """The keys under the floor (more than ``margin``, with what is under) and the still keys out
    of balance (more than ``balance_margin`` outside their support)."""
    pts = np.concatenate([posed.positions[keys], posed.effectors[keys]], axis=1)  # (K, J + E, 3)
    depth = floor - pts[..., UP]  # (K, J + E)
    out: dict[int, KeyCheck] = {}
    for k in np.flatnonzero(depth.max(axis=1) > margin):
        under = np.flatnonzero(depth[k] > margin)
        flag = Flag("under", [int(keys[k]) + 1], float(depth[k].max()), "cm", _parts(sk, under))
        out.setdefault(int(k), KeyCheck(int(keys[k]) + 1, int(k) + 1)).flags.append(flag)
    same = np.abs(pts[1:] - pts[:-1]).max(axis=(1, 2)) <= SAME_POSITIONS  # (K - 1,)
    still = np.zeros(len(keys), bool)
    still[:-1] |= same
    still[1:] |= same
    if len(keys) == 1:
        still[:] = True
    if still.any():
        com = centre_of_mass(
            sk, type(posed)(posed.positions[keys[still]], posed.rotations[keys[still]], posed.effectors[keys[still]])
        )
        for k, c in zip(np.flatnonzero(still), com):
            hull = convex_hull(contact_points(sk, pts[k], floor))
            d = signed_distance(c[[0, 2]], hull)
            if not np.isfinite(d) or d > balance_margin:
                what = "no support under the body" if not np.isfinite(d) else "outside the support"
                flag = Flag("balance", [int(keys[k]) + 1], float(d) if np.isfinite(d) else float("inf"), "cm", what)
                out.setdefault(int(k), KeyCheck(int(keys[k]) + 1, int(k) + 1)).flags.append(flag)
    return [out[k] for k in sorted(out)]


def _parts(sk, points) -> str:
    """The body parts the points (joint indices, then J + end-effector indices) belong to, in
    words: "the feet", "the left foot", "the feet, RKNEE"."""
    n = len(sk)
    feet = {}
    pair = legs(sk)
    if pair is not None:
        foot_names = {c.effector: c.name for c in contacts(sk) if c.foot}
        for leg in pair:
            feet[int(leg.end)] = feet[n + int(leg.effector)] = foot_names.get(leg.effector, sk.names[leg.end])
    on = list(dict.fromkeys(feet[p] for p in points if p in feet))
    words = ["the feet"] if len(on) == 2 and all(w.endswith("foot") for w in on) else [f"the {w}" for w in on]
    names = [sk.names[p] if p < n else sk.effector_names[p - n] for p in points if p not in feet]
    if len(names) > NAMED_POINTS:
        names = names[:NAMED_POINTS] + [f"{len(names) - NAMED_POINTS} more points"]
    return ", ".join(words + names)


def pair_joint(limb, which: str) -> int:
    return int(getattr(limb, which))


def _sides(sk, cands):
    """(left leg, right leg) when the figure's feet are named by side, else None."""
    feet = {c.name: c.limb for c in cands if c.foot}
    if "left foot" in feet and "right foot" in feet:
        return feet["left foot"], feet["right foot"]
    return None


_WORDS = {
    "limit": lambda f: f"{int(f.value)} state{'s' if f.value != 1 else ''} outside joint limits ({f.what})",
    "slide": lambda f: f"{f.what} slides {f.value:.2g} cm",
    "floor": lambda f: f"a foot goes {f.value:.2g} cm under the floor",
    "float": lambda f: f"no foot on the floor (up to {f.value:.2g} cm above it)",
    "cross": lambda f: f"the legs cross (by up to {f.value:.2g} cm)",
    "drift": lambda f: f"identical keys, but the figure moves {f.value:.2g} cm ({f.what})",
    "spike": lambda f: f"a pop: angular speed jumps to {f.value:.3g}°/frame ({f.what})",
    "flight": lambda f: f"a flight {f.value:.3g} % off gravity (the centre of mass falls at {f.what}, not {-G:.0f})",
    "balance": lambda f: (
        "held with no support under the body"
        if f.what.startswith("no support")
        else f"held out of balance: the centre of mass is {f.value:.3g} cm outside the support"
    ),
    "under": lambda f: (
        f"{f.what} {'are' if f.what.startswith('the feet') or ',' in f.what else 'is'} {f.value:.3g} cm under the floor"
    ),
}


def describe_flag(flag: Flag) -> str:
    """One flag in words, with its frames."""
    return f"{_WORDS[flag.kind](flag)} at frame{'s' if len(flag.frames) != 1 else ''} {frame_ranges(flag.frames)}"


def summary(report: CheckReport) -> list[str]:
    """Lines for people: one per flagged gap, or one saying the film is clean."""
    if report.clean:
        n = len(report.gaps)
        return [f"clean: {n} gap{'s' if n != 1 else ''} checked, nothing flagged"]
    out = []
    for k in report.keys:
        for f in k.flags:
            out.append(f"key {k.number} (frame {k.key}): {_WORDS[f.kind](f)}")
    for g in report.gaps:
        for f in g.flags:
            out.append(f"keys {g.keys[0]}–{g.keys[1]}: {describe_flag(f)}")
    return out


__all__ = ["KINDS", "Flag", "GapCheck", "KeyCheck", "CheckReport", "check_film", "summary", "describe_flag"]
