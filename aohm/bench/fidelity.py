"""Inbetweening fidelity on real captures (``aohm bench fidelity``).

Keep every k-th frame of a capture as a key (k = 5, 15, 30), inbetween the k − 1 frames between
them, and compare the world positions of every joint in the inbetweens with the capture's own.
The yardstick is the baseline of motion in-betweening papers, computed independently of AOHM's
interpolator: scipy's Slerp of every joint's local rotation, lerp of the root, composed joint by
joint here (not by ``aohm.kinematics.fk``). A ratio below 1 means AOHM's inbetweens are closer to
the real motion than the baseline. Targets, default mode: ≤ 0.8 at k = 5 and 15, ≤ 1.0 at 30.

Every capture of tests/data/bvh is used three ways (``variants``): as captured; with independent
Gaussian noise of 1.5° (standard deviation) added to every rotation channel of the file, the way
a markerless capture jitters; and played 2× fast (every other frame, the frame time doubled),
motion as fast as dance. A k needs two whole gaps (2k + 1 frames); a shorter capture is named as
skipped for that k.

On the noisy captures the error is measured against the noisy capture, as the keys come from it.
Its inbetween frames then carry noise that no interpolator can know (it is independent of the
keys), and for noise symmetric about the true pose ``E|a + n| ≥ E|n|`` whatever ``a`` is (the
triangle inequality on ``±n``). So the distance of the clean capture from the noisy one at the
inbetween frames, divided by the baseline's error, is a floor under the ratio of any
interpolator that passes through the keys: ``noise floor`` in the figure's note. Beside it, the
default mode's ratio from the clean capture's keys (measured against the noisy capture still):
the distance between the two figures is what the noise in the keys costs.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from aohm.bench import Result
from aohm.bench.bvh import BVH_DIR
from aohm.interp import DEFAULT_MODE, inbetween
from aohm.io.bvh import capture_film, frame_rate
from aohm.io.bvh_parse import BvhCapture, parse_bvh
from aohm.io.text import read_text
from aohm.kinematics.fk import forward, local_rotations
from aohm.model.film import Film

STEPS = (5, 15, 30)
TARGETS = {5: "≤ 0.8", 15: "≤ 0.8", 30: "≤ 1.0"}
#: The noise of the markerless variant: degrees (standard deviation) on every rotation channel.
NOISE_DEGREES = 1.5
#: The noise's seed, so that every run measures the same noisy capture.
NOISE_SEED = 1991
VARIANTS = ("as captured", f"{NOISE_DEGREES:g}° noise", "2× fast")


def compose(skeleton, roots, local) -> np.ndarray:
    """World joint positions (F, J, 3) from local rotations (F, J, 3, 3), joint by joint."""
    f, j = local.shape[:2]
    world = np.empty_like(local)
    pos = np.empty((f, j, 3))
    for i in range(j):  # per joint (the tree), each over all frames at once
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


def noisy(capture: BvhCapture, degrees: float = NOISE_DEGREES, seed: int = NOISE_SEED) -> BvhCapture:
    """The capture with independent Gaussian noise (σ = ``degrees``) on every rotation channel."""
    rng = np.random.default_rng(seed)
    motion = capture.motion.copy()
    columns = [
        j.first_column + c
        for j in capture.joints
        for c, name in enumerate(j.channels)
        if name.lower().endswith("rotation")
    ]
    motion[:, columns] += rng.normal(0.0, degrees, (len(motion), len(columns)))
    return dataclasses.replace(capture, motion=motion)


def faster(capture: BvhCapture) -> BvhCapture:
    """The capture played 2× fast: every other frame, each shown twice as long."""
    # the rate the file means (1/30 written 0.033333), halved exactly
    return dataclasses.replace(
        capture, motion=capture.motion[::2].copy(), frame_time=2.0 / frame_rate(capture), frame_time_text=""
    )


def variants(path: Path) -> dict[str, tuple[Film, Film | None]]:
    """{variant: (film, the clean film at the same frames or None)} for one capture file."""
    capture = parse_bvh(read_text(path), path)
    clean = capture_film(capture, path).film
    return {
        VARIANTS[0]: (clean, None),
        VARIANTS[1]: (capture_film(noisy(capture), path).film, clean),
        VARIANTS[2]: (capture_film(faster(capture), path).film, None),
    }


def noisy_figures(noisy_film: Film, clean: Film, k: int, base_error: float) -> tuple[float, float]:
    """(noise floor, from noise-free keys), each over the baseline's error on the noisy capture.

    The floor (module docstring) is the clean capture's mean distance from the noisy one at the
    inbetween frames: no interpolator through the keys gets below it. The second is AOHM's
    inbetweens of the clean capture's keys, measured against the noisy capture: what the default
    mode would score if the keys had no noise, so the rest of the figure is the keys' noise."""
    sk = noisy_film.skeleton
    n = (len(noisy_film) - 1) // k * k + 1
    inb = np.ones(n, bool)
    inb[::k] = False
    truth = forward(sk, noisy_film.roots[:n], noisy_film.angles[:n]).positions[inb]
    err = lambda p: float(np.linalg.norm(p[inb] - truth, axis=-1).mean()) / base_error
    return err(forward(sk, clean.roots[:n], clean.angles[:n]).positions), err(ours(clean, k))


def captures() -> list[Path]:
    return sorted(BVH_DIR.glob("*.bvh")) if BVH_DIR.is_dir() else []


def run() -> list[Result]:
    try:
        import scipy  # noqa: F401  (deferred, optional: the baseline's slerp; absent → skipped)
    except ImportError:
        return [
            Result(
                "inbetweening fidelity on captures", None, "×", skipped="scipy not installed (pip install '.[bench]')"
            )
        ]
    found = captures()
    if not found:
        return [Result("inbetweening fidelity on captures", None, "×", skipped=f"no capture in {BVH_DIR}")]

    out = []
    for path in found:
        films = variants(path)
        if len(films[VARIANTS[0]][0]) < 2 * STEPS[0] + 1:
            frames = len(films[VARIANTS[0]][0])
            out.append(
                Result(
                    f"fidelity {path.name}",
                    None,
                    "×",
                    skipped=f"{frames} frames: two gaps of {STEPS[0]} need {2 * STEPS[0] + 1}",
                )
            )
            continue
        for variant, (film, clean) in films.items():
            for k in STEPS:
                name = f"fidelity {path.name} {variant}, keys every {k} frames: default ({DEFAULT_MODE}) / slerp+lerp"
                if len(film) < 2 * k + 1:
                    out.append(Result(name, None, "×", skipped=f"{len(film)} frames: two gaps of {k} need {2 * k + 1}"))
                    continue
                eb, r = ratios(film, k, ("linear", DEFAULT_MODE))
                note = f"slerp+lerp {eb:.3g}, linear (eq. 5) {r['linear']:.2f}×"
                if clean is not None:
                    floor, keyed = noisy_figures(film, clean, k, eb)
                    note += f", noise floor {floor:.2f}×, from noise-free keys {keyed:.2f}×"
                out.append(Result(name, r[DEFAULT_MODE], "×", target=TARGETS[k], note=note))
    return out
