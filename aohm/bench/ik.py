"""Joint-positioning speed and quality: ``aohm bench ik``.

Goals are made by forward kinematics from random in-limit poses of the default figure's right
arm and left leg, so every one is reachable within the limits. AOHM's analytic reach solves
them one at a time (the dispatcher a drag or a menu command calls) and all at once (the batched
call spline paths use). ikpy solves the same arm goals in the same run: its chain is the
shoulder as Rz(φ)·Ry(θ)·Rz(γ) (our swing-twist with ψ = γ + φ) and the elbow's flexion, with
the closest per-axis bounds ikpy can express (θ, φ boxed around the limit polygon, γ given the
twist range, the elbow's [0°, 145°]); every answer is then checked against the real limits.
A solve succeeds when the joint lands within 0.01 cm of the goal inside every limit.

Every single solve starts from the initial pose, as a menu command would; the single-goal
path remembers the frame above the limb from call to call (a drag keeps the body still), so a
second arm figure moves the body between calls to show the cost without it.

A single-solve figure is the median solve of one pass over the goals; the passes are repeated
(``ROUNDS``) and the figure is the fastest pass, the median pass beside it, with ikpy's pass
run in the same round as ours so that their ratio compares runs on the same machine.
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from aohm.bench import Result
from aohm.bench.timing import Timing
from aohm.io.figure import default_skeleton
from aohm.kinematics import reach
from aohm.kinematics.fk import forward
from aohm.kinematics.positioning import position_joint
from aohm.model.pose import Pose, limit_mask

TOLERANCE = 0.01  # cm
SINGLE = 300
BATCH = 10_000
PEER = 40
ROUNDS = 5


def _timing(pass_medians) -> Timing:
    """The fastest and the median of several passes' median solve times."""
    return Timing(float(np.min(pass_medians)), float(np.median(pass_medians)))


def random_limb_angles(sk, limb, n, rng):
    angles = np.broadcast_to(sk.rest_state, (n, len(sk), 3)).copy()
    lim = sk.limits[limb.upper]
    got = []
    while sum(len(g) for g in got) < n:
        s = np.column_stack([rng.uniform(0, 180, 4 * n), rng.uniform(-180, 180, 4 * n), rng.uniform(-180, 180, 4 * n)])
        got.append(s[lim.inside(s)])
    angles[:, limb.upper] = np.concatenate(got)[:n]
    fl = sk.limits[limb.middle].theta
    angles[:, limb.middle, 0] = rng.uniform(fl.lo, fl.hi, n)
    return angles


def _goals(sk, joint, n, rng):
    limb = reach.limb_of(sk, joint)
    angles = random_limb_angles(sk, limb, n, rng)
    roots = np.broadcast_to(sk.rest_root(), (n, 3))
    return limb, forward(sk, roots, angles).positions[:, limb.end]


def _single_pass(sk, joint, goals):
    """(median seconds per solve, the results) of one pass over ``goals``."""
    pose = Pose.initial(sk)
    position_joint(sk, pose, joint, goals[0])  # warm the limb cache
    times, results = [], []
    for g in goals:  # timed on their own; checked afterwards
        t0 = time.perf_counter()
        r = position_joint(sk, pose, joint, g)
        times.append(time.perf_counter() - t0)
        results.append(r)
    return float(np.median(times)), results


def _single(sk, joint, goals, rounds: int = ROUNDS, between=None):
    """(Timing of the passes, success rate, violations, largest miss); ``between(round)`` runs
    after each of our passes (the peer's pass in the same round)."""
    medians, results = [], None
    for k in range(rounds):
        m, got = _single_pass(sk, joint, goals)
        medians.append(m)
        results = results or got
        if between is not None:
            between(k)
    ok = bad = 0
    errs = []
    for r in results:
        inside = bool(limit_mask(sk, r.pose.angles[None]).all())
        bad += not inside
        ok += r.reached and r.distance <= TOLERANCE and inside
        errs.append(r.distance)
    return _timing(medians), ok / len(goals), bad, float(np.max(errs))


def _moving_body(sk, joint, goals) -> Timing:
    """Median single solve when the body above the limb moves between calls (the root shifts
    with the goal, so the geometry is the same but the remembered frame never applies)."""
    base = Pose.initial(sk)
    medians = []
    for _ in range(ROUNDS):
        times = []
        for i, g in enumerate(goals):
            shift = np.array([0.01 * (i + 1), 0.0, 0.0])
            pose = Pose(base.root + shift, base.angles)
            t0 = time.perf_counter()
            position_joint(sk, pose, joint, g + shift)
            times.append(time.perf_counter() - t0)
        medians.append(np.median(times))
    return _timing(medians)


def _solver_only(sk, limb, goals) -> Timing:
    pose = Pose.initial(sk)
    medians = []
    for _ in range(ROUNDS):
        times = []
        for g in goals:
            t0 = time.perf_counter()
            reach.solve(sk, limb, pose.root, pose.angles, g[None])
            times.append(time.perf_counter() - t0)
        medians.append(np.median(times))
    return _timing(medians)


def _ikpy_chain(sk, limb):
    # here: ikpy is the optional peer (the bench extra); without it its figures are skipped
    from ikpy.chain import Chain
    from ikpy.link import OriginLink, URDFLink

    lim = sk.limits[limb.upper]
    thetas = [v[0] for v in lim.polygon.vertices] if lim.polygon is not None else [0, 180]
    th = (0.0, np.radians(max(thetas)))
    psi = (np.radians(lim.psi.lo), np.radians(lim.psi.hi)) if lim.psi is not None else (-np.pi, np.pi)
    fl = np.radians([sk.limits[limb.middle].theta.lo, sk.limits[limb.middle].theta.hi])
    z, y, o = np.array([0, 0, 1.0]), np.array([0, 1.0, 0]), np.zeros(3)
    links = [
        OriginLink(),
        URDFLink("shoulder_phi", o, o, rotation=z, bounds=(-np.pi, np.pi)),
        URDFLink("shoulder_theta", o, o, rotation=y, bounds=th),
        URDFLink("shoulder_gamma", o, o, rotation=z, bounds=psi),
        URDFLink(
            "elbow",
            np.array([0, 0, limb.upper_length]),
            np.array([0, 0, limb.bend_azimuth]),
            rotation=y,
            bounds=tuple(fl),
        ),
        URDFLink("wrist", np.array([0, 0, limb.lower_length]), o, joint_type="fixed"),
    ]
    return Chain(links, active_links_mask=[False, True, True, True, True, False])


def _peer_pass(sk, limb, goals):
    """One pass of ikpy on the same arm: a function ``() -> (median seconds, success rate,
    violations)``, or None when ikpy is not installed."""
    try:
        chain = _ikpy_chain(sk, limb)
    except ImportError:
        return None
    return lambda: _ikpy_solves(sk, limb, chain, goals)


def _ikpy_solves(sk, limb, chain, goals):
    pose = Pose.initial(sk)
    frames, origin = reach.parent_frames(sk, limb, pose.root[None], pose.angles[None])
    local = (goals - origin) @ frames[0]  # goals in the shoulder's limit frame
    rest = np.radians(pose.angles[limb.upper])
    q0 = np.array([0.0, rest[1], rest[0], rest[2] - rest[1], 0.0, 0.0])
    times, ok, bad = [], 0, 0
    for g, gl in zip(goals, local):
        with warnings.catch_warnings():  # ikpy warns when it clips the start into its bounds
            warnings.simplefilter("ignore")
            t0 = time.perf_counter()
            q = chain.inverse_kinematics(gl, initial_position=q0)
            times.append(time.perf_counter() - t0)
        state = pose.angles.copy()
        th, ph = q[2], q[1]
        if th < 0:
            th, ph = -th, ph + np.pi
        state[limb.upper] = np.degrees(
            [th, (ph + np.pi) % (2 * np.pi) - np.pi, (q[3] + q[1] + np.pi) % (2 * np.pi) - np.pi]
        )
        state[limb.middle, 0] = np.degrees(q[4])
        got = forward(sk, pose.root, state).positions[limb.end]
        inside = bool(limit_mask(sk, state[None]).all())
        bad += not inside
        ok += np.linalg.norm(got - g) <= TOLERANCE and inside
    return float(np.median(times)), ok / len(goals), bad


def run() -> list[Result]:
    sk = default_skeleton()
    rng = np.random.default_rng(7)
    out: list[Result] = []
    arm, arm_goals = _goals(sk, "RWRIST", SINGLE, rng)
    peer_pass = _peer_pass(sk, arm, arm_goals[:PEER])
    peer_rounds = []  # ikpy's pass in the same round as ours
    t_arm, s_arm, v_arm, e_arm = _single(
        sk, "RWRIST", arm_goals, between=None if peer_pass is None else lambda k: peer_rounds.append(peer_pass())
    )
    if peer_pass is not None:
        peer = peer_rounds[0]
        t_peer = _timing([r[0] for r in peer_rounds])
        out.append(
            Result.timed(
                "ik single solve, arm (median solve)",
                t_arm,
                "µs",
                1e6,
                "ikpy",
                t_peer,
                target="≤ 100 µs, ≥ 400× ikpy",
                note=f"ikpy on {PEER} of the {SINGLE} goals",
            )
        )
        out.append(
            Result(
                "ik success, arm",
                100 * s_arm,
                "%",
                "ikpy",
                100 * peer[1],
                None,
                target="100 %",
                note=f"within {TOLERANCE} cm and inside every limit",
            )
        )
        out.append(
            Result(
                "ik limit violations, arm",
                v_arm,
                "solves",
                "ikpy",
                peer[2],
                None,
                target="0",
                note="ikpy's bounds are per-axis boxes; the real limits are a polygon + twist range",
            )
        )
    else:
        out.append(
            Result.timed(
                "ik single solve, arm (median solve)",
                t_arm,
                "µs",
                1e6,
                target="≤ 100 µs",
                note="ikpy not installed (pip install .[bench])",
            )
        )
        out.append(Result("ik success, arm", 100 * s_arm, "%", target="100 %"))
        out.append(Result("ik limit violations, arm", v_arm, "solves", target="0"))
    out.append(Result("ik largest miss, arm", e_arm, "cm", target="≤ 1e-6"))
    out.append(
        Result.timed(
            "ik single solve, arm, body moving (median solve)",
            _moving_body(sk, "RWRIST", arm_goals),
            "µs",
            1e6,
            target="≤ 100 µs",
            note="the frame above the shoulder recomputed every call",
        )
    )
    out.append(
        Result.timed(
            "ik solver alone, arm (median solve, reach.solve of one goal)",
            _solver_only(sk, arm, arm_goals),
            "µs",
            1e6,
            target="≤ 100 µs",
            note="without the dispatcher's checks and result",
        )
    )
    leg, leg_goals = _goals(sk, "LANKLE", SINGLE, rng)
    t_leg, s_leg, v_leg, e_leg = _single(sk, "LANKLE", leg_goals)
    out.append(Result.timed("ik single solve, leg (median solve)", t_leg, "µs", 1e6, target="≤ 100 µs"))
    out.append(Result("ik success, leg", 100 * s_leg, "%", target="100 %"))
    out.append(Result("ik limit violations, leg", v_leg, "solves", target="0"))
    # one vectorised call over many goals (spline paths, drags)
    _, many = _goals(sk, "RWRIST", BATCH, rng)
    roots = np.broadcast_to(sk.rest_root(), (BATCH, 3))
    angles = np.broadcast_to(sk.rest_state, (BATCH, len(sk), 3))
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        res, ok, _ = reach.reach_batch(sk, roots, angles, "RWRIST", many)
        times.append(time.perf_counter() - t0)
    t_batch = Timing(float(np.min(times)), float(np.median(times))).per(BATCH)
    got = forward(sk, roots, res).positions[:, arm.end]
    miss = float(np.max(np.linalg.norm(got - many, axis=1)))
    inside = limit_mask(sk, res).all(axis=1)
    out.append(
        Result.timed(
            f"ik batch, arm ({BATCH} goals in one call)",
            t_batch,
            "µs per goal",
            1e6,
            target="≤ 10 µs",
            note=f"success {100 * np.mean(ok & inside):.2f} %, "
            f"violations {int(np.sum(~inside))}, largest miss {miss:.2e} cm",
        )
    )
    return out
