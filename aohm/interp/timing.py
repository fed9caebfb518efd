"""Where the frames of a re-interpolated film fall: key-frames, gaps and the parameter u.

Between consecutive key-frames i and i+1 there are n_i inbetweens (thesis eq. 5, k = 1..n);
the k-th sits at u = k / (n_i + 1) of its gap. Everything downstream works on the arrays built
here (one entry per output frame), which is what lets every mode run as one numpy pass over
all gaps, frames and joints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aohm.errors import AohmError
from aohm.policy import INTERPOLATION_BYTES_PER_JOINT_FRAME, INTERPOLATION_MEMORY_BYTES

#: More inbetweens than this in one gap is certainly a typing error (10 minutes at 25 fps is 15 000).
MAX_INBETWEENS_PER_GAP = 100_000
#: A re-interpolated film longer than this would not fit in memory comfortably (≈ 450 MB).
MAX_TOTAL_FRAMES = 1_000_000


class InterpolationError(AohmError):
    """Inbetweening was asked for something it cannot do (too few keys, bad counts, ...)."""


@dataclass(frozen=True)
class Timing:
    """The layout of the output film.

    counts: (G,) inbetweens per gap, G = number of keys - 1.
    gap:    (F,) gap of each output frame (the last key-frame belongs to the last gap).
    u:      (F,) position in its gap, 0 at the gap's first key, 1 at the last key-frame.
    key_frames: (K,) output index of each key-frame.
    """

    counts: np.ndarray
    gap: np.ndarray
    u: np.ndarray
    key_frames: np.ndarray

    @property
    def frames(self) -> int:
        return len(self.u)

    @property
    def is_key(self) -> np.ndarray:
        keys = np.zeros(self.frames, bool)
        keys[self.key_frames] = True
        return keys

    def gap_frames(self, g: int) -> slice:
        """Output indices of gap g's inbetweens (without its key-frames)."""
        return slice(int(self.key_frames[g]) + 1, int(self.key_frames[g + 1]))


def current_counts(keys: np.ndarray) -> np.ndarray:
    """Inbetweens now between consecutive key-frames of a film (its key times)."""
    idx = np.flatnonzero(keys)
    return np.diff(idx) - 1


def gap_counts(inbetweens, n_keys: int) -> np.ndarray:
    """Validate ``inbetweens`` (one whole number or one per gap) into a (G,) int array."""
    if n_keys < 2:
        raise InterpolationError(f"inbetweening needs at least two key-frames; the film has {n_keys}")
    g = n_keys - 1
    raw = np.asarray(inbetweens, dtype=object)
    values = raw.ravel().tolist()
    if raw.ndim > 1 or (raw.ndim == 1 and len(values) != g):
        raise InterpolationError(
            f"give one number of inbetweens for the whole film or one per gap: the film has "
            f"{n_keys} key-frames, so {g} gap{'s' if g != 1 else ''}, not {len(values)} numbers"
        )
    for v in values:
        if (
            isinstance(v, bool)
            or not isinstance(v, (int, np.integer))
            and not (isinstance(v, (float, np.floating)) and float(v).is_integer())
        ):
            raise InterpolationError(f"the number of inbetweens must be a whole number, not {v!r}")
        if v < 0:
            raise InterpolationError(f"the number of inbetweens cannot be negative ({int(v)})")
        if v > MAX_INBETWEENS_PER_GAP:
            raise InterpolationError(
                f"{int(v)} inbetweens in one gap is more than the {MAX_INBETWEENS_PER_GAP} allowed"
            )
    counts = np.broadcast_to(np.asarray([int(v) for v in values], np.int64), (g,)).copy()
    total = int(counts.sum()) + n_keys
    if total > MAX_TOTAL_FRAMES:
        raise InterpolationError(f"the film would have {total} frames, more than the {MAX_TOTAL_FRAMES} allowed")
    return counts


#: The joints assumed when the caller does not say (the human figure of data/joint.file).
DEFAULT_JOINTS = 18


def check_memory(frames: int, joints: int = DEFAULT_JOINTS) -> None:
    """Refuse, before anything is allocated, a result that would not fit the memory budget of
    one interpolation (aohm.policy: a MemoryError half way is no message)."""
    per_frame = max(int(joints), 1) * INTERPOLATION_BYTES_PER_JOINT_FRAME
    need = int(frames) * per_frame
    if need > INTERPOLATION_MEMORY_BYTES:
        fit = INTERPOLATION_MEMORY_BYTES // per_frame
        raise InterpolationError(
            f"{frames} frames of a {joints}-joint figure would need about {need / 2**20:.0f} MB, more "
            f"than the {INTERPOLATION_MEMORY_BYTES / 2**20:.0f} MB one interpolation may use: at most "
            f"{fit} frames fit; use fewer inbetweens"
        )


def layout(counts: np.ndarray, joints: int = DEFAULT_JOINTS) -> Timing:
    """Frame layout for per-gap inbetween counts (G,); ``joints`` sizes the memory check."""
    counts = np.asarray(counts, np.int64)
    per_gap = counts + 1  # frames owned by each gap: its first key + inbetweens
    starts = np.concatenate([[0], np.cumsum(per_gap)])
    total = int(starts[-1]) + 1  # + the last key-frame
    check_memory(total, joints)
    gap = np.empty(total, np.int64)
    gap[:-1] = np.repeat(np.arange(len(counts)), per_gap)
    gap[-1] = len(counts) - 1
    k = np.arange(total) - starts[gap]
    u = k / per_gap[gap]
    u[-1] = 1.0
    return Timing(counts, gap, u, starts.copy())
