"""The words stage 2 shares: the world's up axis, what counts as already there, and the sliding
joints' shifts of some frames. (The contact tolerance's one home is ``aohm.policy``.)"""

from __future__ import annotations

#: World up (docs/design.md section 3: Y up); the root is lowered and raised along it.
UP = 1
#: A limb whose end is this close (cm) to where it must be is left as it is.
ALREADY_THERE = 1e-9


def shifts_at(shifts, rows):
    """The sliding joints' shifts of frames ``rows`` (None when the figure has none)."""
    return None if shifts is None else shifts[rows]
