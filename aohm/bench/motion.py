"""Menu commands and the WALK: applying a 20-operation command ≤ 1 ms,
WALK with 10 steps ≤ 50 ms. No peer library does either; the per-step model check
(aohm.model.pose.check_state, the reference limit test) is shown beside the fast one.

The motion itself: every ordered pair of the 16 system
commands as a two-key film with 10 inbetweens in the default mode, linted by ``aohm check``
(counts of each flag, target all 0, and the time to make and check them), and the fidelity of
the inbetweens on real captures (``aohm.bench.fidelity``).
"""

from __future__ import annotations

import time

import numpy as np

from aohm.bench import Result, fidelity
from aohm.bench.timing import measure, measure_pair
from aohm.interp import inbetween
from aohm.interp.check import KINDS, check_film
from aohm.io.figure import default_skeleton
from aohm.model.film import Film
from aohm.model.pose import Pose, check_state
from aohm.motion.command import MenuCommand, apply_command, rotated_state
from aohm.motion.library import load_library
from aohm.motion.operations import Rotation, Translation
from aohm.motion.walk import plan_walk, walk


def twenty_operations(library) -> MenuCommand:
    """STEP-RIGHT's first 18 rotations, a translation and a turn: 20 operations."""
    ops = list(library.get("STEP-RIGHT").operations)[:18] + [Translation(0.0, 0.0, 5.0), Rotation("WAIST", 3, 10.0)]
    return MenuCommand("BENCH-20", False, ops)


def twenty_joints() -> MenuCommand:
    """20 rotations each on a different joint or axis than the one before: no grouping."""
    joints = ["RKNEE", "LKNEE", "RELBOW", "LELBOW", "NECK"]
    ops = [Rotation(joints[i % 5], 1 if i % 2 == 0 else 3, 1.0) for i in range(20)]
    return MenuCommand("BENCH-20-JOINTS", False, ops)


def _reference_apply(skeleton, pose, command):
    """The same rotations checked one by one with the model's reference check_state."""
    p = pose.copy()
    for op in command.operations:
        if isinstance(op, Rotation):
            j = skeleton.joint_index(op.joint)
            new = rotated_state(skeleton, j, p.angles[j], op)
            try:
                check_state(skeleton, j, new)
            except Exception:
                continue
            p.angles[j] = new
    return p


def command_matrix(sk, lib, inbetweens: int = 10):
    """(flag counts {kind: gaps flagged}, films, seconds to inbetween, seconds to check)."""
    names = lib.system_names()
    p0 = Pose.initial(sk)
    poses = {n: apply_command(sk, p0, lib.get(n), lib).pose for n in names}
    counts = dict.fromkeys(KINDS, 0)
    t_make = t_check = 0.0
    for a in names:
        for b in names:
            pa, pb = poses[a], poses[b]
            film = Film(sk, np.stack([pa.root, pb.root]), np.stack([pa.angles, pb.angles]))
            t0 = time.perf_counter()
            out, _ = inbetween(film, inbetweens)
            t1 = time.perf_counter()
            report = check_film(out)
            t_check += time.perf_counter() - t1
            t_make += t1 - t0
            for kind, n in report.counts().items():
                counts[kind] += n
    return counts, len(names) ** 2, t_make, t_check


def run() -> list[Result]:
    sk = default_skeleton()
    lib, _ = load_library(user_path=False, skeleton=sk)
    p0 = Pose.initial(sk)
    cmd = twenty_operations(lib)
    flat = twenty_joints()
    t_cmd, t_ref = measure_pair(lambda: apply_command(sk, p0, cmd, lib), lambda: _reference_apply(sk, p0, cmd),
                                repeat=7, number=50, peer_number=10)
    t_flat = measure(lambda: apply_command(sk, p0, flat, lib), repeat=7, number=50)
    t_plan = measure(lambda: plan_walk(sk, steps=10), repeat=7)
    t_walk = measure(lambda: walk(sk, steps=10), repeat=5)
    t_lib = measure(lambda: load_library(user_path=False, skeleton=sk), repeat=5)
    counts, films, t_make, t_check = command_matrix(sk, lib)
    flagged = sum(counts.values())

    return [
        Result(f"every ordered pair of the system commands ({films} films, 10 inbetweens, default mode): "
               "gaps flagged by aohm check", float(flagged), "gaps", target="≤ 0",
               note=", ".join(f"{k} {n}" for k, n in counts.items())),
        Result(f"  the {films} films inbetweened", t_make * 1e3, "ms"),
        Result(f"  the {films} films checked", t_check * 1e3, "ms"),
        *fidelity.run(),
        Result.timed("apply a 20-operation command (18 of STEP-RIGHT + T + turn)", t_cmd, "ms", 1e3,
                     "per-step model check_state", t_ref, target="≤ 1 ms"),
        Result.timed("apply 20 rotations on alternating joints (no grouping)", t_flat, "ms", 1e3, target="≤ 1 ms"),
        Result.timed("WALK 10 steps: plan the 41 key-frames", t_plan, "ms", 1e3, target="≤ 50 ms"),
        Result.timed("WALK 10 steps: key-frames + inbetweens (151 frames, planted feet)", t_walk, "ms", 1e3,
                     target="≤ 50 ms"),
        Result.timed("load the system library (16 commands)", t_lib, "ms", 1e3),
    ]
