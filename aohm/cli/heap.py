"""How the process keeps memory it freed: fixed glibc malloc thresholds, set once at start.

Why: the work of an import, an inbetween or a frame is a few large numpy temporaries
(a capture's (F, J, 3, 3) rotations are ~2 MB each). glibc's default policy is dynamic: it
hands a freed block back to the kernel when it sits at the top of the heap or was mapped on
its own, and the next run of the same work faults every page in again, zero-filled. Which
way it goes depends on the heap's layout, so the same process is fast or slow for good: in
about two runs of three, importing the walk capture took 3 600 page faults and ~10 ms of its
37 ms (measured with getrusage). Fixed thresholds make freed blocks stay in the
heap for the next use: 0 faults, 27 ms, in every run.

The cost is memory kept: up to ``TRIM`` bytes of freed heap stay with the process. Nothing is
done off glibc (mallopt is absent or a stub there), and it is never an error.
"""

from __future__ import annotations

import ctypes
import sys

#: mallopt's parameter numbers (glibc malloc.h).
M_TRIM_THRESHOLD = -1
M_MMAP_THRESHOLD = -3

#: Blocks below this size come from the heap, not from a mapping of their own: glibc's own
#: upper bound on 64-bit systems (a larger value is refused).
MMAP = 32 * 1024 * 1024
#: Freed memory at the top of the heap is handed back only above this much.
TRIM = 256 * 1024 * 1024


def keep_freed_memory() -> bool:
    """Fix the thresholds; True when glibc took both."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    return bool(mallopt(M_MMAP_THRESHOLD, MMAP)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM))
