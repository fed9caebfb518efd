"""Algorithmic paths for one joint (thesis section 3.2.3, eqs. 7–13).

Between two key-frames the animator inserts N control points with a tangent at each, plus a
tangent at each key; the joint's own positions in the two keys are the first and last control
points. That makes N + 1 cubic Hermite segments (eqs. 10–13). The gap's parameter
s = k / (n + 1) runs over the segments in turn: segment i covers s ∈ [i/(N+1), (i+1)/(N+1)]
with its own t ∈ [0, 1], and tangents are derivatives with respect to that t (cm per
segment). At each inbetween the joint is put on the path and the limb's other joints come from
the batched reach solver; frames where the path point is out of reach keep their stage 1 / 2
states and are reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.interp import hermite
from aohm.interp.timing import InterpolationError
from aohm.kinematics.fk import forward
from aohm.kinematics.reach import reach_batch


@dataclass(frozen=True)
class JointPath:
    """A path for ``joint`` from key-frame ``start`` (1-based frame number in the film being
    interpolated) to the next key-frame.

    points:   (N, 3) control points between the keys, world cm (N may be 0);
    tangents: (N + 2, 3) tangents at the start key, at each control point, at the end key;
    end:      optionally the next key-frame's number, checked against the film.
    """

    joint: str
    start: int
    points: np.ndarray
    tangents: np.ndarray
    end: int | None = None

    def __post_init__(self):
        p = np.asarray(self.points, float).reshape(-1, 3)
        t = np.asarray(self.tangents, float)
        if t.shape != (len(p) + 2, 3):
            raise InterpolationError(
                f"path for {self.joint}: {len(p)} control points need {len(p) + 2} tangents "
                f"(start key, each point, end key), got {t.size // 3 if t.ndim else 0}"
            )
        if not (np.isfinite(p).all() and np.isfinite(t).all()):
            raise InterpolationError(f"path for {self.joint}: control points and tangents must be finite")
        object.__setattr__(self, "points", p)
        object.__setattr__(self, "tangents", t)

    @property
    def segments(self) -> int:
        return len(self.points) + 1

    def control_points(self, first, last) -> np.ndarray:
        """All N + 2 control points, with the joint's positions in the two keys at the ends."""
        return np.vstack([np.asarray(first, float)[None], self.points, np.asarray(last, float)[None]])

    def segment_of(self, s):
        """(segment index, t within it) for gap parameters s ∈ [0, 1]."""
        x = np.asarray(s, float) * self.segments
        i = np.clip(np.floor(x).astype(int), 0, self.segments - 1)
        return i, x - i

    def at(self, first, last, s) -> np.ndarray:
        """Path positions (len(s), 3) at gap parameters s, from the key positions first, last."""
        cp = self.control_points(first, last)
        i, t = self.segment_of(s)
        return hermite.evaluate(cp[i], cp[i + 1], self.tangents[i], self.tangents[i + 1], t)


def paths_by_gap(paths, skeleton, key_numbers: list[int]) -> list[tuple[int, JointPath]]:
    """Validate the ``paths`` argument into (gap index, path) pairs.

    ``paths`` maps a joint name to one JointPath or a sequence of them (different gaps).
    """
    out: list[tuple[int, JointPath]] = []
    seen: set[tuple[int, str]] = set()
    for name, value in (paths or {}).items():
        skeleton.joint_index(name)  # UnknownJoint for a bad name
        items = [value] if isinstance(value, JointPath) else list(value)
        for path in items:
            if not isinstance(path, JointPath):
                raise InterpolationError(f"paths[{name!r}]: expected a JointPath, not {type(path).__name__}")
            if path.joint != name:
                raise InterpolationError(f"paths[{name!r}] holds a path for {path.joint}")
            if path.start not in key_numbers or path.start == key_numbers[-1]:
                raise InterpolationError(
                    f"path for {name}: frame {path.start} is not a key-frame followed by another "
                    f"(key-frames: {', '.join(map(str, key_numbers))})"
                )
            gap = key_numbers.index(path.start)
            if path.end is not None and path.end != key_numbers[gap + 1]:
                raise InterpolationError(
                    f"path for {name}: the key-frame after {path.start} is {key_numbers[gap + 1]}, not {path.end}"
                )
            if (gap, name) in seen:
                raise InterpolationError(f"two paths for {name} from key-frame {path.start}")
            seen.add((gap, name))
            out.append((gap, path))
    return out


def follow_paths(skeleton, timing, roots, angles, gap_paths, inbetween=None) -> list[int]:
    """Put each path's joint on its path at every inbetween of its gap (angles changed in place),
    by the analytic reach (``aohm.kinematics.reach.reach_batch``).

    Returns the 0-based output frames whose path point was out of reach (they keep their
    states).
    """
    unreachable: list[int] = []
    inb = ~timing.is_key if inbetween is None else inbetween
    for gap, path in gap_paths:
        rows = np.arange(int(timing.key_frames[gap]) + 1, int(timing.key_frames[gap + 1]))
        rows = rows[inb[rows]]
        if len(rows) == 0:
            continue
        j = skeleton.joint_index(path.joint)
        ends = forward(
            skeleton, roots[timing.key_frames[[gap, gap + 1]]], angles[timing.key_frames[[gap, gap + 1]]]
        ).positions[:, j]
        goals = path.at(ends[0], ends[1], timing.u[rows])
        solved, ok, _ = reach_batch(skeleton, roots[rows], angles[rows], path.joint, goals)
        ok = np.asarray(ok, bool)
        angles[rows[ok]] = np.asarray(solved)[ok]
        unreachable.extend(int(r) for r in rows[~ok])
    return sorted(unreachable)
