"""Menu commands and the WALK: applying a 20-operation command ≤ 1 ms,
WALK with 10 steps ≤ 50 ms. No peer library does either; the per-step model check
(aohm.model.pose.check_state, the reference limit test) is shown beside the fast one.

The motion itself: every ordered pair of the 16 system
commands as a two-key film with 10 inbetweens in the default mode, linted by ``aohm check``
(counts of each flag, target all 0, and the time to make and check them). The fidelity of the
inbetweens on real captures is a topic of its own (``aohm bench fidelity``).

Grounded keys: every chain stand → A → B (256) and stand → A → B → C (4 096) of the
system commands, each applied to the pose the last one left, 10 inbetweens, checked — the flags
apart from balance (target 0), and the held keys out of balance on their own line; the centre of
mass of 100 000 frames; and inbetweening with the floor (stage 2's grounding) against without.
"""

from __future__ import annotations

import itertools
import time

import numpy as np

from aohm.bench import Result, median_time
from aohm.bench.timing import measure, measure_pair
from aohm.interp.balance import centre_of_mass
from aohm.kinematics.fk import forward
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


def chain_matrix(sk, lib, depth: int, inbetweens: int = 10):
    """({kind: films flagged}, films, seconds) for every chain stand → c1 → … → c_depth."""
    names = lib.system_names()
    cache = {(): Pose.initial(sk)}

    def pose(chain):
        if chain not in cache:
            cache[chain] = apply_command(sk, pose(chain[:-1]), lib.get(chain[-1]), lib).pose
        return cache[chain]

    counts = dict.fromkeys(KINDS, 0)
    t0 = time.perf_counter()
    films = 0
    for chain in itertools.product(names, repeat=depth):
        poses = [pose(chain[:i]) for i in range(depth + 1)]
        film = Film(sk, np.stack([p.root for p in poses]), np.stack([p.angles for p in poses]))
        out, _ = inbetween(film, inbetweens)
        for kind, n in check_film(out).counts().items():
            counts[kind] += bool(n)
        films += 1
    return counts, films, time.perf_counter() - t0


def grounding_cost(sk, lib, inbetweens: int = 10, jumps: int = 32) -> tuple[float, float]:
    """Seconds (the fastest of runs interleaved with each other) to inbetween, with grounding and
    flight and without either: the 256 chained pairs
    (stage 2's floor rule against floor=None) and ``jumps`` evaluations of the demo jump (its
    gaps in the air follow gravity, ``aohm.interp.flight.ballistic``, against the same keys with
    no gap marked in the air and floor=None)."""
    from dataclasses import replace

    from aohm import demo_film
    from aohm.interp.live import evaluate
    from aohm.io.film import load_film

    names = lib.system_names()
    p0 = Pose.initial(sk)
    films = []
    for a, b in itertools.product(names, repeat=2):
        pa = apply_command(sk, p0, lib.get(a), lib).pose
        pb = apply_command(sk, pa, lib.get(b), lib).pose
        films.append(Film(sk, np.stack([p0.root, pa.root, pb.root]), np.stack([p0.angles, pa.angles, pb.angles])))
    jump = load_film(demo_film("jump"))
    grounded = [jump.copy() for _ in range(jumps)]
    free = [jump.copy() for _ in range(jumps)]
    for f in free:
        f.flight[:] = False
        f.inbetweening = replace(f.inbetweening, floor=None)
    # interleaved, the fastest of each: run one after the other, a loaded machine's swings made
    # the ratio anything from 0.98 to 2.4 between runs
    with_floor, without = measure_pair(
        lambda: ([inbetween(f, inbetweens) for f in films], [evaluate(f) for f in grounded]),
        lambda: ([inbetween(f, inbetweens, floor=None) for f in films], [evaluate(f) for f in free]),
        repeat=3,
    )
    return with_floor.min, without.min


def com_time(sk, frames: int = 100_000) -> tuple[float, float]:
    """(seconds for the centre of mass of posed frames, seconds for forward kinematics of them)."""
    rng = np.random.default_rng(0)
    angles = np.broadcast_to(sk.rest_state, (frames, len(sk), 3)) + rng.normal(0, 10, (frames, len(sk), 3))
    roots = np.broadcast_to(sk.rest_root(), (frames, 3)).copy()
    t_fk = median_time(lambda: forward(sk, roots, angles), repeat=3)
    posed = forward(sk, roots, angles)
    t_com = median_time(lambda: centre_of_mass(sk, posed), repeat=5)
    return t_com, t_fk


def _flags(counts: dict) -> tuple[float, str]:
    others = {k: n for k, n in counts.items() if k != "balance"}
    return float(sum(others.values())), ", ".join(f"{k} {n}" for k, n in others.items())


def run() -> list[Result]:
    sk = default_skeleton()
    lib, _ = load_library(user_path=False, skeleton=sk)
    p0 = Pose.initial(sk)
    cmd = twenty_operations(lib)
    flat = twenty_joints()
    t_cmd, t_ref = measure_pair(
        lambda: apply_command(sk, p0, cmd, lib),
        lambda: _reference_apply(sk, p0, cmd),
        repeat=7,
        number=50,
        peer_number=10,
    )
    t_flat = measure(lambda: apply_command(sk, p0, flat, lib), repeat=7, number=50)
    t_plan = measure(lambda: plan_walk(sk, steps=10), repeat=7)
    t_walk = measure(lambda: walk(sk, steps=10), repeat=5)
    t_lib = measure(lambda: load_library(user_path=False, skeleton=sk), repeat=5)
    counts, films, t_make, t_check = command_matrix(sk, lib)
    pairs, n_pairs, t_pairs = chain_matrix(sk, lib, 2)
    triples, n_triples, t_triples = chain_matrix(sk, lib, 3)
    t_com, t_fk = com_time(sk)
    t_floor, t_free = grounding_cost(sk, lib)

    return [
        Result(
            f"every ordered pair of the system commands ({films} films, 10 inbetweens, default mode): "
            "gaps flagged by aohm check, balance apart",
            _flags(counts)[0],
            "gaps",
            target="≤ 0",
            note=_flags(counts)[1],
        ),
        Result(
            "  of them, a command held out of balance (one foot, no seat, behind the heels, on the toes)",
            float(counts["balance"]),
            "keys",
        ),
        Result(f"  the {films} films inbetweened", t_make * 1e3, "ms"),
        Result(f"  the {films} films checked", t_check * 1e3, "ms"),
        Result(
            f"chains stand → A → B of the system commands ({n_pairs} films, 10 inbetweens): films flagged "
            "by aohm check, balance apart",
            _flags(pairs)[0],
            "films",
            target="≤ 0",
            note=f"{_flags(pairs)[1]}; {t_pairs:.1f} s",
        ),
        Result(
            "  of them, held keys out of balance (a pose's own fault: one foot, no seat, behind the heels)",
            float(pairs["balance"]),
            "films",
        ),
        Result(
            f"chains stand → A → B → C ({n_triples} films): films flagged, balance apart",
            _flags(triples)[0],
            "films",
            target="≤ 0",
            note=f"{_flags(triples)[1]}; {t_triples:.1f} s",
        ),
        Result("  of them, held keys out of balance", float(triples["balance"]), "films"),
        Result(
            "centre of mass of 100 000 posed frames",
            t_com * 1e3,
            "ms",
            target="≤ 50 ms",
            note=f"forward kinematics of them: {t_fk * 1e3:.0f} ms",
        ),
        Result(
            "inbetween the 256 chained pairs and 32 jumps with grounding and flight (stage 2's floor, the "
            "jump's gaps in the air ballistic) against without",
            t_floor * 1e3,
            "ms",
            "floor=None",
            t_free * 1e3,
            t_floor / t_free,
            target="ratio ≤ 1.2×",
        ),
        Result.timed(
            "apply a 20-operation command (18 of STEP-RIGHT + T + turn)",
            t_cmd,
            "ms",
            1e3,
            "per-step model check_state",
            t_ref,
            target="≤ 1 ms",
        ),
        Result.timed("apply 20 rotations on alternating joints (no grouping)", t_flat, "ms", 1e3, target="≤ 1 ms"),
        Result.timed("WALK 10 steps: plan the 41 key-frames", t_plan, "ms", 1e3, target="≤ 50 ms"),
        Result.timed(
            "WALK 10 steps: key-frames + inbetweens (151 frames, planted feet)", t_walk, "ms", 1e3, target="≤ 50 ms"
        ),
        Result.timed("load the system library (16 commands)", t_lib, "ms", 1e3),
    ]
