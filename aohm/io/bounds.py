"""The one limit on coordinates and angles, for every reader and every writer.

Every number a film, a BVH capture, a figure file or a path file gives for a place (cm) is
within ±``MAX_COORDINATE``, every joint angle (degrees) within ±``MAX_ANGLE`` (both in
``aohm.policy``): beyond them sums of offsets, interpolation and forward kinematics
overflow to infinity on the way to a pose. The readers refuse a number beyond them with the
file and line; the writers refuse to write a film that a reader would refuse, so the program
never writes what it cannot open again.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from aohm.errors import FormatError
from aohm.policy import MAX_ANGLE, MAX_COORDINATE, MAX_FPS, MIN_FPS

COORDINATE_NOTE = "the largest coordinate this program takes"
ANGLE_NOTE = "the largest angle this program takes"


def beyond(values, limit: float) -> np.ndarray:
    """Where ``values`` are beyond ±``limit`` (NaN and infinity included)."""
    return ~(np.abs(np.asarray(values, float)) <= limit)


def fps_ok(fps) -> bool:
    """A frame rate every reader takes and every writer can write (BVH: Frame Time = 1/fps)."""
    return bool(np.isfinite(fps) and MIN_FPS <= fps <= MAX_FPS)


FPS_RANGE = f"a positive number of frames per second from {MIN_FPS:g} to {MAX_FPS:g}"


def coordinate_ok(values) -> bool:
    return not beyond(values, MAX_COORDINATE).any()


def angle_ok(values) -> bool:
    return not beyond(values, MAX_ANGLE).any()


def coordinate_words(v: float, what: str) -> str:
    """'WHAT: V is beyond ±1e+12, the largest coordinate this program takes'."""
    return f"{what}: {v:g} is beyond ±{MAX_COORDINATE:g}, {COORDINATE_NOTE}"


def angle_words(v: float, what: str) -> str:
    return f"{what}: {v:g}° is beyond ±{MAX_ANGLE:g}°, {ANGLE_NOTE}"


def check_coordinates(values, path, line: int | None, what: str) -> None:
    """A FormatError on ``line`` if any of ``values`` (cm) is beyond ±MAX_COORDINATE."""
    bad = beyond(values, MAX_COORDINATE).ravel()
    if bad.any():
        raise FormatError(path, line, coordinate_words(float(np.ravel(values)[int(np.argmax(bad))]), what))


def check_angles(values, path, line: int | None, what: str) -> None:
    """A FormatError on ``line`` if any of ``values`` (degrees) is beyond ±MAX_ANGLE."""
    bad = beyond(values, MAX_ANGLE).ravel()
    if bad.any():
        raise FormatError(path, line, angle_words(float(np.ravel(values)[int(np.argmax(bad))]), what))


def first_bad_row(data: np.ndarray, columns: dict[str, tuple[slice, float]]) -> tuple[int, str, float, float] | None:
    """The first row of ``data`` holding a value beyond its limit, as (row, column name, value,
    limit), or None. ``columns``: name → (column slice, limit); the checks are vectorised."""
    found = None
    for name, (cols, limit) in columns.items():
        block = data[:, cols]
        if not block.size:
            continue
        bad = beyond(block, limit)
        rows = bad.any(axis=1)
        if rows.any():
            r = int(np.argmax(rows))
            if found is None or r < found[0]:
                c = int(np.argmax(bad[r]))
                found = (r, name, float(block[r, c]), limit)
    return found


def _say(name: str, value: float, limit: float) -> str:
    unit = "°" if limit == MAX_ANGLE else ""
    note = ANGLE_NOTE if limit == MAX_ANGLE else COORDINATE_NOTE
    return f"{name} {value:g}{unit} is beyond ±{limit:g}{unit}, {note}"


def film_columns(joints: int, shifts: int) -> dict[str, tuple[slice, float]]:
    """The limits of a film's frame-line numbers: root x y z, θ φ ψ per joint, then x y z per
    sliding joint (docs/formats.md, the film format)."""
    a = 3 + 3 * joints
    return {
        "root": (slice(0, 3), MAX_COORDINATE),
        "angle": (slice(3, a), MAX_ANGLE),
        "shift": (slice(a, a + 3 * shifts), MAX_COORDINATE),
    }


def check_frame_table(
    data: np.ndarray, columns: dict[str, tuple[slice, float]], path, line_of: Callable[[int], int]
) -> None:
    """A FormatError on the line of the first frame (``line_of(row)``) holding a number beyond
    its limit ("frame line: angle 40000° is beyond ±36000°, ...")."""
    found = first_bad_row(data, columns)
    if found is not None:
        row, name, value, limit = found
        raise FormatError(path, line_of(row), "frame line: " + _say(name, value, limit))


def nth_filled_line(lines: list[str], start: int, k: int) -> int:
    """The 1-based number of the ``k``-th (0-based) line at or after index ``start`` that holds
    anything but blanks and comments: the line of frame k of a table without blank lines."""
    seen = -1
    for n in range(start, len(lines)):
        if lines[n].split("#", 1)[0].strip():
            seen += 1
            if seen == k:
                return n + 1
    return len(lines)


def frame_problem(roots, angles, shifts=None) -> tuple[int, str] | None:
    """The first frame (0-based) whose numbers leave the one limit, and what ("root 1e+13 is
    beyond ..."), or None: roots (F, 3), angles (F, J, 3), shifts (F, J, 3) or None."""
    n = len(roots)
    j = int(np.prod(np.shape(angles)[1:])) // 3 if n else 0
    parts = [np.asarray(roots, float).reshape(n, 3), np.asarray(angles, float).reshape(n, 3 * j)]
    if shifts is not None:
        parts.append(np.asarray(shifts, float).reshape(n, 3 * j))
    found = first_bad_row(np.concatenate(parts, axis=1), film_columns(j, j if shifts is not None else 0))
    if found is None:
        return None
    row, name, value, limit = found
    return row, _say(name, value, limit)


def film_problem(film) -> str | None:
    """Why ``film`` cannot be written so that the readers take it back ('frame 3: root 1e+13
    is beyond ...'), or None: the writers' side of the one limit."""
    if not fps_ok(film.fps):
        return f"fps {film.fps:g} is not {FPS_RANGE}"
    found = frame_problem(
        film.roots, np.reshape(film.angles, (len(film), len(film.skeleton), 3)), getattr(film, "shifts", None)
    )
    return None if found is None else f"frame {found[0] + 1}: {found[1]}"
