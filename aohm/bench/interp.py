"""Inbetweening speed: a 100-key film with 10 inbetweens per gap (1090 frames).

Targets: stage 1 ≤ 10 ms, with stage 2 ≤ 30 ms; a 100-frame Hermite path with
reach at every frame ≤ 10 ms. Keys are random in-limit poses of the default figure, with the
left foot planted in every other gap so that stage 2 has work to do. Both feet planted (leg
reach at every inbetween) is timed on a crouch of the default figure and, in a source
checkout (tests/data/bvh), of the 55-joint mixamo figure (free legs, two-bone solve).
"""

from __future__ import annotations

import numpy as np

from aohm.bench import Result
from aohm.bench.timing import measure, measure_pair
from aohm.bench.bvh import BVH_DIR  # the real captures (a source checkout's tests/data/bvh)
from aohm.interp import JointPath, inbetween, interpolate_states
from aohm.interp.timing import layout
from aohm.io.bvh import load_bvh
from aohm.io.figure import default_skeleton
from aohm.kinematics.dls import solve_dls
from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.pose import Pose, random_in_limit_states
from aohm.model.rotation import wrap_degrees

FEET_INBETWEENS = 1000

KEYS = 100
INBETWEENS = 10


def key_film(skeleton, rng) -> Film:
    angles = random_in_limit_states(skeleton, KEYS, rng, spread=30.0)
    roots = np.cumsum(rng.uniform(-5, 5, (KEYS, 3)), axis=0) + skeleton.rest_root()
    # plant the left foot in every other gap: copy key i's left leg and root into key i+1
    leg = [skeleton.index[n] for n in ("LHIP", "LKNEE", "LANKLE")]
    for i in range(0, KEYS - 1, 2):
        angles[i + 1, leg] = angles[i, leg]
        angles[i + 1, 0] = angles[i, 0]
        roots[i + 1] = roots[i]
    return Film(skeleton, roots, angles, np.ones(KEYS, bool))


def per_frame_loop(film, n):
    """The reference the vectorised pass is measured against: eq. 5 one frame at a time."""
    idx = np.flatnonzero(film.keys)
    roots, angles = [], []
    for g in range(len(idx) - 1):
        a0, a1 = film.angles[idx[g]], film.angles[idx[g + 1]]
        r0, r1 = film.roots[idx[g]], film.roots[idx[g + 1]]
        d = wrap_degrees(a1 - a0)
        for k in range(n + 1):
            angles.append(a0 + k * d / (n + 1))
            roots.append(r0 + k * (r1 - r0) / (n + 1))
    angles.append(film.angles[idx[-1]])
    roots.append(film.roots[idx[-1]])
    return np.array(roots), np.array(angles)


def run() -> list[Result]:
    sk = default_skeleton()
    rng = np.random.default_rng(5)
    film = key_film(sk, rng)
    timing = layout(np.full(KEYS - 1, INBETWEENS))
    zeros = np.zeros(KEYS)
    t0, t_loop = measure_pair(
        lambda: interpolate_states(film, timing, "linear", timing.u, zeros, zeros, zeros),
        lambda: per_frame_loop(film, INBETWEENS),
        repeat=5,
    )
    t1 = measure(lambda: inbetween(film, INBETWEENS, "linear", stage2=False), repeat=7)
    t2 = measure(lambda: inbetween(film, INBETWEENS), repeat=7)
    t1d = measure(lambda: inbetween(film, INBETWEENS, stage2=False), repeat=7)
    ts = measure(lambda: inbetween(film, INBETWEENS, "slerp", stage2=False), repeat=5)
    tk = measure(lambda: inbetween(film, INBETWEENS, "spline", stage2=False), repeat=5)
    out, rep = inbetween(film, INBETWEENS)
    frames = len(out)
    results = [
        Result.timed(
            "eq. 5 interpolation alone, all gaps × frames × joints in one pass",
            t0,
            "ms",
            1e3,
            "per-frame Python loop",
            t_loop,
        ),
        Result.timed(
            f"stage 1, linear, {KEYS} keys × {INBETWEENS} inbetweens ({frames} frames), with limit correction",
            t1,
            "ms",
            1e3,
            target="≤ 10",
        ),
        Result.timed("stage 1, the default rotation spline (clamped), with limit correction", t1d, "ms", 1e3),
        Result.timed("stage 1 + stage 2, default mode (held contacts, the floor)", t2, "ms", 1e3, target="≤ 30"),
        Result.timed("stage 1, slerp mode", ts, "ms", 1e3),
        Result.timed("stage 1, spline mode", tk, "ms", 1e3),
    ]
    two = Film(sk, film.roots[:2].copy(), film.angles[:2].copy(), np.ones(2, bool))
    two.angles[:] = sk.rest_state
    two.roots[:] = sk.rest_root()
    ankle = forward(sk, two.roots[0], two.angles[0]).positions[sk.index["LANKLE"]]
    path = JointPath("LANKLE", 1, ankle[None] + [0, 10, 5], [[0, 20, 10], [0, 0, 10], [0, -20, 10]])
    tp = measure(lambda: inbetween(two, 100, stage2=False, paths={"LANKLE": path}), repeat=7)
    results.append(Result.timed("100-frame Hermite path with reach at every frame", tp, "ms", 1e3, target="≤ 10"))
    results += both_feet(sk)
    return results


def _crouch(sk, root1, angles1, feet, ankles, drop=4.0, forward_cm=3.0):
    """A key pair: key 2 lowered and moved forward, its feet put back by least squares."""
    p1 = forward(sk, root1, angles1)
    goals = {n: p1.positions[sk.index[n]] for n in ankles}
    goals.update({n: p1.effectors[sk.effector_names.index(n)] for n in feet})
    solved = solve_dls(sk, Pose(root1 + [0.0, -drop, forward_cm], angles1.copy()), goals, move_root=False)
    return Film(sk, np.stack([root1, solved.pose.root]), np.stack([angles1, solved.pose.angles]), np.ones(2, bool))


def both_feet(sk) -> list[Result]:
    out = []
    rest = sk.rest_state.copy()
    for knee, ankle in (("LKNEE", "LANKLE"), ("RKNEE", "RANKLE")):
        rest[sk.index[knee], 0], rest[sk.index[ankle], 0] = 20.0, 10.0
    film = _crouch(sk, sk.rest_root(), rest, ("LANKLE.end", "RANKLE.end"), ("LANKLE", "RANKLE"))
    t = measure(lambda: inbetween(film, FEET_INBETWEENS), repeat=5)
    _, rep = inbetween(film, FEET_INBETWEENS)
    out.append(
        Result.timed(
            f"both feet planted, {FEET_INBETWEENS} inbetweens, analytic leg reach (18 joints)",
            t,
            "ms",
            1e3,
            note=f"{rep.said[0]}, slide {rep.max_foot_slide_cm:.2f} cm",
        )
    )
    capture = BVH_DIR / "mixamo_55joints.bvh"
    if not capture.is_file():
        out.append(
            Result("both feet planted, mixamo capture (free legs)", None, "ms", skipped=f"{capture} not present")
        )
        return out

    cap = load_bvh(capture)
    m = cap.skeleton
    film = _crouch(
        m,
        cap.roots[0].copy(),
        cap.angles[0].copy(),
        ("mixamorig:LeftToeBase.end", "mixamorig:RightToeBase.end"),
        ("mixamorig:LeftFoot", "mixamorig:RightFoot"),
        drop=6.0,
        forward_cm=4.0,
    )
    t = measure(lambda: inbetween(film, FEET_INBETWEENS), repeat=5)
    _, rep = inbetween(film, FEET_INBETWEENS)
    out.append(
        Result.timed(
            f"both feet planted, {FEET_INBETWEENS} inbetweens, two-bone reach ({len(m)}-joint mixamo capture)",
            t,
            "ms",
            1e3,
            note=f"{rep.said[0]}, slide {rep.max_foot_slide_cm:.2f} cm",
        )
    )
    return out
