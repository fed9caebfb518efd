"""Flight: a body off the floor moves as a body does.

A frame touches the floor when its lowest point (any joint or end-effector) is within
:data:`aohm.kinematics.support.ON_FLOOR` of it. Between a **take-off** (the last frame with a
contact) and the **landing** (the next frame with one) the centre of mass (``aohm.interp.balance``)
follows a parabola under gravity, g = 9.81 m/s², timed by the film's frame time, with constant
horizontal speed: from where it is at the take-off frame to where it is at the landing frame,

    x(t) = x_T + (x_L − x_T) · t / τ,      y(t) = y_T + v₀ t − g t² / 2,   v₀ = (y_L − y_T) / τ + g τ / 2,

τ the flight's time. The root is moved so that this holds (moving the whole body moves its
centre of mass by as much); rotations stay as the keys and the inbetweens say. The apex is where
physics puts it: a key inside the flight that disagrees is moved, and said. Or, as an option
(``keep_keys``), the keys in the air stay where they are and the flight's time is adjusted to
them (:func:`flight_frames`).

Flight is part of inbetweening. A film marks the gaps that are in the air (``Film.flight``, at
the key that starts each; the film file's ``gaps`` block says ``flight on``); a run of such gaps
is one flight, from the key before it (the take-off) to the key after it (the landing). The live
inbetweener (``aohm.interp.live``) evaluates those gaps as any other and then
:func:`ballistic` moves the root of each inbetween so that the centre of mass is on the parabola
between the take-off and the landing keys, plus a smooth curve through what the keys in the air
are off it (a Catmull-Rom curve of their offsets, 0 at both ends): the keys stay exactly as the
animator set them, and a key on the parabola gives pure gravity. :func:`fly` (``aohm fly``) is
the edit that makes a flight: it keys the take-off and the landing, marks the gaps, and puts the
keys in the air on the parabola (or retimes the flight to them).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.errors import AohmError
from aohm.interp.balance import centre_of_mass
from aohm.kinematics.fk import forward
from aohm.kinematics.support import FLOOR, ON_FLOOR
from aohm.interp.splines import spline_keys
from aohm.model.film import Film

#: Gravity, cm/s².
G = 981.0
UP = 1
#: A key moved by more than this (cm) is said.
MOVED = 0.5
#: A flight is judged against gravity when it is this many frames long or longer.
JUDGED_FROM = 4
#: A run of frames off the floor is a flight only when the body's lowest point rises this high
#: (cm) in it: a captured walk whose floor is a few cm off (the shared walk: its lowest point 2 to
#: 6.7 cm above y = 0) has both feet "off the floor" for half a second at a time, and is no jump.
CLEARANCE = 10.0


class FlightError(AohmError):
    """A flight that cannot be: take-off and landing on one frame, a frame time of 0."""


@dataclass
class FlightReport:
    flights: list = field(default_factory=list)  # (take-off, landing) 1-based frames
    moved_keys: list = field(default_factory=list)  # (key frame, cm moved)
    retimed: list = field(default_factory=list)  # (take-off, landing as it was, s before, s after)

    def lines(self) -> list[str]:
        out = [
            f"flight from frame {t} to {l}: the body follows gravity ({l - t - 1} frames in the air)"
            for t, l in self.flights
        ]
        out += [
            f"key-frame {f} is inside a flight and was moved {cm:.3g} cm to where gravity puts it"
            for f, cm in self.moved_keys
        ]
        out += [
            f"the flight from frame {t} (landing at frame {l}) was {b:.3g} s and is now {a:.3g} s: "
            "the keys in the air are kept and gravity goes through them"
            for t, l, b, a in self.retimed
        ]
        return out


def lowest(film: Film) -> np.ndarray:
    """(F,) the height of each frame's lowest point (any joint or end-effector)."""
    posed = forward(film.skeleton, film.roots, film.angles, film.shifts)
    return np.minimum(posed.positions[..., UP].min(axis=1), posed.effectors[..., UP].min(axis=1))


def touching(film: Film, floor: float = FLOOR, on_floor: float = ON_FLOOR) -> np.ndarray:
    """(F,) whether each frame's lowest point is on the floor (or under it)."""
    return lowest(film) - floor <= on_floor


def flights(
    low: np.ndarray, floor: float = FLOOR, on_floor: float = ON_FLOOR, clearance: float = CLEARANCE
) -> list[tuple[int, int]]:
    """(take-off, landing) 0-based frames of every run of frames off the floor (``low``: each
    frame's lowest point, as :func:`lowest`) that has a contact on both sides and rises at least
    ``clearance`` above the floor."""
    h = np.asarray(low, float) - floor
    on = np.flatnonzero(h <= on_floor)
    return [(int(a), int(b)) for a, b in zip(on[:-1], on[1:]) if b - a > 1 and h[a + 1 : b].max() >= clearance]


def frame_time_of(film: Film) -> float:
    fps = float(film.fps)
    if not (np.isfinite(fps) and fps > 0):
        raise FlightError(f"a flight needs a frame time: the film's frame rate is {fps:g}")
    return 1.0 / fps


def parabola(start, end, frames: int, frame_time: float, g: float = G) -> np.ndarray:
    """(frames + 1, 3) centre-of-mass points from ``start`` (the take-off frame) to ``end`` (the
    landing, ``frames`` frames later) under gravity, horizontal speed constant."""
    if frames < 1:
        raise FlightError("the take-off and the landing are the same frame: there is no flight")
    if not (np.isfinite(frame_time) and frame_time > 0):
        raise FlightError(f"a flight needs a frame time above 0, not {frame_time:g} s")
    start, end = np.asarray(start, float), np.asarray(end, float)
    k = np.arange(frames + 1)
    t, tau = k * frame_time, frames * frame_time
    out = start + (end - start) * (k / frames)[:, None]
    v0 = (end[UP] - start[UP]) / tau + 0.5 * g * tau
    out[:, UP] = start[UP] + v0 * t - 0.5 * g * t * t
    return out


def flight_gaps(film: Film) -> list[tuple[int, int]]:
    """(first, last) gap indices of each run of gaps marked in the air (``Film.flight``)."""
    kf = np.flatnonzero(film.keys)
    on = film.flight[kf[:-1]] if len(kf) > 1 else np.zeros(0, bool)
    edges = np.diff(np.concatenate([[0], on.astype(np.int8), [0]]))
    return [(int(a), int(b) - 1) for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1))]


def widen(film: Film, first: int, last: int) -> tuple[int, int]:
    """The gap range ``first``..``last`` grown over every flight it touches: a flight's parabola
    is made of its take-off and landing keys, so a change of any of its keys reaches all of it."""
    for a, b in flight_gaps(film):
        if a <= last and first <= b:
            first, last = min(first, a), max(last, b)
    return first, last


def _com(sk, roots, angles, shifts=None) -> np.ndarray:
    return centre_of_mass(sk, forward(sk, roots, angles, shifts))


def ballistic(film: Film, start: int, roots: np.ndarray, angles: np.ndarray, shifts=None, g: float = G) -> None:
    """Move, in place, the roots of evaluated frames ``start``, ``start`` + 1, … (``roots``,
    ``angles``, ``shifts``: their states) that lie inside a flight of ``film``, so that the
    centre of mass follows gravity between the take-off and landing keys (module docstring).
    The keys' own frames are not moved (their offset from the parabola is the curve's there)."""
    runs = flight_gaps(film)
    if not runs:
        return
    dt = frame_time_of(film)
    sk = film.skeleton
    kf = np.flatnonzero(film.keys)
    n = len(roots)
    for g0, g1 in runs:
        at = kf[g0 : g1 + 2]  # the take-off, the keys in the air, the landing
        a, b = int(at[0]), int(at[-1])
        lo, hi = max(a + 1, start), min(b, start + n)
        if lo >= hi:
            continue
        key_com = _com(sk, film.roots[at], film.angles[at], None if film.shifts is None else film.shifts[at])
        path = parabola(key_com[0], key_com[-1], b - a, dt, g)
        rows = np.arange(lo, hi)
        want = path[rows - a]
        if len(at) > 2:  # the keys in the air keep their place
            off = key_com - path[at - a]
            gap = np.clip(np.searchsorted(at, rows, side="right") - 1, 0, len(at) - 2)
            u = (rows - at[gap]) / np.diff(at)[gap]
            want = want + spline_keys(off, gap, u, np.diff(at))
        i = rows - start
        com = _com(sk, roots[i], angles[i], None if shifts is None else shifts[i])
        roots[i] += want - com


def flight_frames(key_com: np.ndarray, at: np.ndarray, frame_time: float, g: float = G) -> np.ndarray:
    """The key frames (0-based, the take-off first) of a flight retimed so that gravity takes the
    centre of mass through its keys in the air (``key_com`` (K, 3), at frames ``at`` (K,)).

    Each key keeps its place in the flight (the fraction α of the flight's time it comes at), so
    a key's height over the line from the take-off to the landing is g α (1 − α) τ² / 2 for a
    flight of time τ (the parabola's formula). τ² is the least-squares fit over the keys in the
    air (exact for one key), and the frames are rounded to whole frames."""
    at = np.asarray(at, int)
    if len(at) < 3:
        raise FlightError("a flight with no key in the air has no key to adjust its time to")
    a, b = int(at[0]), int(at[-1])
    alpha = (at[1:-1] - a) / (b - a)
    y = key_com[:, UP]
    rise = y[1:-1] - (y[0] + alpha * (y[-1] - y[0]))
    c = 0.5 * g * alpha * (1.0 - alpha)
    tau2 = float(np.dot(rise, c) / np.dot(c, c))
    if not tau2 > 0:
        raise FlightError(
            f"the keys in the air (frames {', '.join(str(int(f) + 1) for f in at[1:-1])}) are not above "
            "the line from the take-off to the landing: no flight time puts gravity through them"
        )
    frames = max(int(round(np.sqrt(tau2) / frame_time)), len(at) - 1)
    out = a + np.concatenate([[0], np.rint(alpha * frames), [frames]]).astype(int)
    for i in range(1, len(out)):  # every gap keeps at least one frame
        out[i] = max(out[i], out[i - 1] + 1)
    return out


def fly(
    film: Film,
    takeoff: int | None = None,
    landing: int | None = None,
    *,
    frame_time: float | None = None,
    floor: float = FLOOR,
    g: float = G,
    keep_keys: bool = False,
) -> tuple[Film, FlightReport]:
    """A new film whose body follows gravity through each flight (1-based ``takeoff`` and
    ``landing`` name one; else every flight found in the frames). The take-off and the landing
    become keys, the gaps between them are marked in the air (``Film.flight``), and the keys in
    the air are moved onto the parabola — or, with ``keep_keys``, stay as they are while the
    flight's time is adjusted to them (:func:`flight_frames`). The inbetweens are then evaluated
    (``aohm.interp.live``). ``frame_time``: fly at this frame time (the film's frame rate
    becomes 1 / it). The input is not changed."""
    # deferred: the live inbetweener evaluates flights with this module's ballistic()
    from aohm.interp.live import evaluate, interpolate

    dt = frame_time_of(film) if frame_time is None else float(frame_time)
    if not (np.isfinite(dt) and dt > 0):
        raise FlightError(f"a flight needs a frame time above 0, not {dt:g} s")
    if (takeoff is None) != (landing is None):
        raise FlightError("give both the take-off and the landing frame, or neither")
    if takeoff is not None:
        assert landing is not None  # both or neither, above
        n = len(film)
        for what, f in (("take-off", takeoff), ("landing", landing)):
            if not 1 <= f <= n:
                raise FlightError(f"the {what} frame {f} is not in the film (frames 1 to {n})")
        if landing <= takeoff:
            raise FlightError(
                "the take-off and the landing are the same frame: there is no flight"
                if landing == takeoff
                else f"the landing (frame {landing}) comes before the take-off (frame {takeoff})"
            )
        spans = [(takeoff - 1, landing - 1)]
    else:
        spans = flights(lowest(film), floor)
    out = film.copy()
    out.fps = 1.0 / dt
    sk = film.skeleton
    report = FlightReport()
    for a, b in spans:
        for f in (a, b):
            if not out.keys[f]:
                out.set_key(f + 1)
        kf = np.flatnonzero(out.keys)
        out.flight[kf[(kf >= a) & (kf < b)]] = True
        out.baked[a : b + 1] = False
        out.mark(a, b + 1)
    for a, b in reversed(spans):  # later flights first: a retime moves what follows
        kf = np.flatnonzero(out.keys)
        at = kf[(kf >= a) & (kf <= b)]
        key_com = _com(sk, out.roots[at], out.angles[at], None if out.shifts is None else out.shifts[at])
        if keep_keys and len(at) > 2:
            new = flight_frames(key_com, at, dt, g)
            counts = np.diff(kf) - 1
            first = int(np.searchsorted(kf, a))
            counts[first : first + len(at) - 1] = np.diff(new) - 1
            before = (b - a) * dt
            out, _ = interpolate(out, counts)
            report.retimed.append((a + 1, b + 1, before, (new[-1] - new[0]) * dt))
            continue
        path = parabola(key_com[0], key_com[-1], b - a, dt, g)
        for k, move in zip(at[1:-1], path[at[1:-1] - a] - key_com[1:-1]):
            out.roots[k] += move
            out.mark(int(k))
            cm = float(np.linalg.norm(move))
            if cm > MOVED:
                report.moved_keys.append((int(k) + 1, cm))
    evaluate(out)
    report.flights = [tuple(int(f) + 1 for f in span) for span in _spans_of(out)]
    report.moved_keys.sort()
    return out, report


def _spans_of(film: Film) -> list[tuple[int, int]]:
    kf = np.flatnonzero(film.keys)
    return [(int(kf[a]), int(kf[b + 1])) for a, b in flight_gaps(film)]


def gravity_error(com: np.ndarray, a: int, b: int, frame_time: float, g: float = G) -> float:
    """How far (a fraction: 0.1 is 10 %) the centre of mass's mean vertical acceleration over the
    flight a..b (0-based take-off and landing) is from −g; NaN when the flight is too short."""
    if b - a < JUDGED_FROM:
        return float("nan")
    y = com[a : b + 1, UP]
    acc = (y[2:] - 2.0 * y[1:-1] + y[:-2]) / frame_time**2
    return float(abs(acc.mean() + g) / g)


__all__ = [
    "G",
    "CLEARANCE",
    "FlightError",
    "FlightReport",
    "lowest",
    "touching",
    "flights",
    "parabola",
    "fly",
    "gravity_error",
    "ballistic",
    "flight_gaps",
    "flight_frames",
    "widen",
]
