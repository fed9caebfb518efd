"""Flight: a body off the floor moves as a body does.

A frame touches the floor when its lowest point (any joint or end-effector) is within
:data:`aohm.kinematics.support.ON_FLOOR` of it. Between a **take-off** (the last frame with a
contact) and the **landing** (the next frame with one) the centre of mass (``aohm.interp.balance``)
follows a parabola under gravity, g = 9.81 m/s², timed by the film's frame time, with constant
horizontal speed: from where it is at the take-off frame to where it is at the landing frame,

    x(t) = x_T + (x_L − x_T) · t / τ,      y(t) = y_T + v₀ t − g t² / 2,   v₀ = (y_L − y_T) / τ + g τ / 2,

τ the flight's time. The root is moved so that this holds (moving the whole body moves its
centre of mass by as much); rotations stay as the keys and the inbetweens say. The apex is where
physics puts it: a key inside the flight that disagrees is moved, and said.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.errors import AohmError
from aohm.interp.balance import centre_of_mass
from aohm.kinematics.fk import forward
from aohm.kinematics.support import FLOOR, ON_FLOOR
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
    flights: list = field(default_factory=list)     # (take-off, landing) 1-based frames
    moved_keys: list = field(default_factory=list)  # (key frame, cm moved)

    def lines(self) -> list[str]:
        out = [f"flight from frame {t} to {l}: the body follows gravity ({l - t - 1} frames in the air)"
               for t, l in self.flights]
        out += [f"key-frame {f} is inside a flight and was moved {cm:.3g} cm to where gravity puts it"
                for f, cm in self.moved_keys]
        return out


def lowest(film: Film) -> np.ndarray:
    """(F,) the height of each frame's lowest point (any joint or end-effector)."""
    posed = forward(film.skeleton, film.roots, film.angles, film.shifts)
    return np.minimum(posed.positions[..., UP].min(axis=1), posed.effectors[..., UP].min(axis=1))


def touching(film: Film, floor: float = FLOOR, on_floor: float = ON_FLOOR) -> np.ndarray:
    """(F,) whether each frame's lowest point is on the floor (or under it)."""
    return lowest(film) - floor <= on_floor


def flights(low: np.ndarray, floor: float = FLOOR, on_floor: float = ON_FLOOR,
            clearance: float = CLEARANCE) -> list[tuple[int, int]]:
    """(take-off, landing) 0-based frames of every run of frames off the floor (``low``: each
    frame's lowest point, as :func:`lowest`) that has a contact on both sides and rises at least
    ``clearance`` above the floor."""
    h = np.asarray(low, float) - floor
    on = np.flatnonzero(h <= on_floor)
    return [(int(a), int(b)) for a, b in zip(on[:-1], on[1:]) if b - a > 1 and h[a + 1:b].max() >= clearance]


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


def fly(film: Film, takeoff: int | None = None, landing: int | None = None, *, frame_time: float | None = None,
        floor: float = FLOOR, g: float = G) -> tuple[Film, FlightReport]:
    """A new film whose root follows gravity through each flight (1-based ``takeoff`` and
    ``landing`` name one; else every flight found). The input is not changed."""
    dt = frame_time_of(film) if frame_time is None else float(frame_time)
    if not (np.isfinite(dt) and dt > 0):
        raise FlightError(f"a flight needs a frame time above 0, not {dt:g} s")
    if (takeoff is None) != (landing is None):
        raise FlightError("give both the take-off and the landing frame, or neither")
    if takeoff is not None:
        assert landing is not None   # both or neither, above
        n = len(film)
        for what, f in (("take-off", takeoff), ("landing", landing)):
            if not 1 <= f <= n:
                raise FlightError(f"the {what} frame {f} is not in the film (frames 1 to {n})")
        if landing <= takeoff:
            raise FlightError("the take-off and the landing are the same frame: there is no flight"
                              if landing == takeoff else
                              f"the landing (frame {landing}) comes before the take-off (frame {takeoff})")
        spans = [(takeoff - 1, landing - 1)]
    else:
        spans = flights(lowest(film), floor)
    sk = film.skeleton
    roots = film.roots.copy()
    posed = forward(sk, roots, film.angles, film.shifts)
    com = centre_of_mass(sk, posed)
    report = FlightReport()
    for a, b in spans:
        want = parabola(com[a], com[b], b - a, dt, g)
        move = want[1:-1] - com[a + 1:b]
        roots[a + 1:b] += move
        report.flights.append((a + 1, b + 1))
        for k in np.flatnonzero(film.keys[a + 1:b]):
            cm = float(np.linalg.norm(move[k]))
            if cm > MOVED:
                report.moved_keys.append((a + 2 + int(k), cm))
    out = Film(sk, roots, film.angles.copy(), film.keys.copy(), fps=film.fps, figure=film.figure,
               shifts=None if film.shifts is None else film.shifts.copy())
    return out, report


def gravity_error(com: np.ndarray, a: int, b: int, frame_time: float, g: float = G) -> float:
    """How far (a fraction: 0.1 is 10 %) the centre of mass's mean vertical acceleration over the
    flight a..b (0-based take-off and landing) is from −g; NaN when the flight is too short."""
    if b - a < JUDGED_FROM:
        return float("nan")
    y = com[a:b + 1, UP]
    acc = (y[2:] - 2.0 * y[1:-1] + y[:-2]) / frame_time ** 2
    return float(abs(acc.mean() + g) / g)


__all__ = ["G", "CLEARANCE", "FlightError", "FlightReport", "lowest", "touching", "flights", "parabola", "fly",
           "gravity_error"]
