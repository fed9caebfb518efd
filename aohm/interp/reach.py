"""The batched limb reach solver (issue 3, ``aohm.kinematics.reach``), when it is installed.

Both-feet planting and the animator's joint paths need it; without it they are reported as
unavailable and the frames keep their stage 1 / stage 2 states, never a faked solution.
"""

from __future__ import annotations

import importlib

UNAVAILABLE = "the batched reach solver (aohm.kinematics.reach.reach_batch) is not available"


def reach_solver():
    """``reach_batch(skeleton, roots, angles, joint, goals, swivel=...)`` or None."""
    try:
        module = importlib.import_module("aohm.kinematics.reach")
    except ModuleNotFoundError as e:
        if e.name == "aohm.kinematics.reach":
            return None
        raise
    return getattr(module, "reach_batch", None)
