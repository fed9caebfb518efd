"""Inbetweening fidelity on real captures.

Keep every k-th frame of a capture as a key (k = 5, 15, 30), inbetween the k − 1 frames between
them, and compare the world positions of every joint in the inbetweens with the capture's own.
The yardstick is the baseline of motion in-betweening papers, computed independently of AOHM's
interpolator: scipy's Slerp of every joint's local rotation, lerp of the root, composed joint by
joint here (not by ``aohm.kinematics.fk``). A ratio below 1 means AOHM's inbetweens are closer to
the real motion than the baseline. Targets, default mode: ≤ 0.8 at k = 5 and 15, ≤ 1.0 at 30.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aohm.bench import Result
from aohm.bench.bvh import BVH_DIR
from aohm.interp import DEFAULT_MODE, inbetween
from aohm.io.bvh import load_bvh
from aohm.kinematics.fk import forward, local_rotations
from aohm.model.film import Film

STEPS = (5, 15, 30)
TARGETS = {5: "≤ 0.8", 15: "≤ 0.8", 30: "≤ 1.0"}
MIN_FRAMES = 200


def compose(skeleton, roots, local) -> np.ndarray:
    """World joint positions (F, J, 3) from local rotations (F, J, 3, 3), joint by joint."""
    f, j = local.shape[:2]
    world = np.empty_like(local)
    pos = np.empty((f, j, 3))
    for i in range(j):                 # per joint (the tree), each over all frames at once
        p = skeleton.parents[i]
        if p < 0:
            world[:, i], pos[:, i] = local[:, i], roots
        else:
            world[:, i] = world[:, p] @ local[:, i]
            pos[:, i] = pos[:, p] + np.einsum("fab,b->fa", world[:, p], skeleton.offsets[i])
    return pos


def baseline(skeleton, film: Film, k: int) -> np.ndarray:
    """Slerp of each joint's local rotation and lerp of the root between every k-th frame."""
    # deferred: scipy is an optional dependency ('.[bench]'); run() skips without it
    from scipy.spatial.transform import Rotation, Slerp

    n = (len(film) - 1) // k * k + 1
    keys = np.arange(0, n, k)
    t = np.arange(n)
    local = local_rotations(skeleton, film.angles[keys])
    out = np.empty((n, len(skeleton), 3, 3))
    for j in range(len(skeleton)):
        out[:, j] = Slerp(keys, Rotation.from_matrix(local[:, j]))(t).as_matrix()
    roots = np.stack([np.interp(t, keys, film.roots[keys, c]) for c in range(3)], axis=1)
    return compose(skeleton, roots, out)


def ours(film: Film, k: int, mode: str = DEFAULT_MODE) -> np.ndarray:
    n = (len(film) - 1) // k * k + 1
    keys = np.zeros(n, bool)
    keys[::k] = True
    f = Film(film.skeleton, film.roots[:n].copy(), film.angles[:n].copy(), keys, fps=film.fps)
    out, _ = inbetween(f, k - 1, mode)
    return forward(film.skeleton, out.roots, out.angles).positions


def ratios(film: Film, k: int, modes=(DEFAULT_MODE,)) -> tuple[float, dict]:
    """(baseline mean error in the film's units, {mode: our error / baseline error})."""
    sk = film.skeleton
    truth = forward(sk, film.roots, film.angles).positions
    base = baseline(sk, film, k)
    n = len(base)
    inb = np.ones(n, bool)
    inb[::k] = False
    err = lambda p: float(np.linalg.norm(p[inb] - truth[:n][inb], axis=-1).mean())
    eb = err(base)
    return eb, {m: err(ours(film, k, m)) / eb for m in modes}


def captures() -> list[Path]:
    if not BVH_DIR.is_dir():
        return []
    return [p for p in sorted(BVH_DIR.glob("*.bvh")) if len(load_bvh(p)) >= MIN_FRAMES]


def run() -> list[Result]:
    try:
        import scipy  # noqa: F401  (deferred, optional: the baseline's slerp; absent → skipped)
    except ImportError:
        return [Result("inbetweening fidelity on captures", None, "×", skipped="scipy not installed (pip install '.[bench]')")]
    found = captures()
    if not found:
        return [Result("inbetweening fidelity on captures", None, "×", skipped=f"no capture of {MIN_FRAMES}+ frames in {BVH_DIR}")]

    out = []
    for path in found:
        film = load_bvh(path)
        for k in STEPS:
            eb, r = ratios(film, k, ("linear", DEFAULT_MODE))
            out.append(Result(f"fidelity {path.name}, keys every {k} frames: default ({DEFAULT_MODE}) error / slerp+lerp",
                              r[DEFAULT_MODE], "×", target=TARGETS[k],
                              note=f"slerp+lerp {eb:.3g}, linear (eq. 5) {r['linear']:.2f}×"))
    return out
