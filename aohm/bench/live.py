"""Live animation: what keeping every inbetween current costs (``aohm.interp.live``).

The film: 10 000 frames with a key every 10 frames (1 000 keys, the marching keys of
films/march.film in turn), default mode (the spline), stage 2 on, nothing baked. Measured:

- one key edit: a key's elbow (then its knee) changed, then the gaps it reaches evaluated
  (``settle``, told the joint as the editor's pose edits tell it), median over edits of keys
  spread through the film — the elbow is an arm stage 2 does not see (its stage 1 alone), the
  knee a leg (the whole two-stage inbetweener);
- evaluating the whole film from its keys;
- opening it: reading the file and checking every inbetween against its keys (what `aohm` and
  the editor do with a .film);
- memory: the film's arrays (keys, per-joint keys, baked marks, gap settings and the cache)
  against the evaluated frames alone.

Targets from the issue: ≤ 3 ms, ≤ 0.5 s, ≤ 1 s, ≤ 2×.

Layers: an additive layer over 1 000 frames of the same film (both arms' and the
torso's offsets, a falloff of 30): one change of its weight (the frames it covers composed
again: what a step of the weight slider costs before painting), and one key edit under it
(the base found beneath, its gaps settled, the layer composed over them).

Pins: a standing figure, 10 000 frames with a key every 10, both ankles pinned over 1 000
frames; the pelvis of keys inside them moved: one step of a drag (the frame's pinned legs
solved again, as the editor does at each step), and one key edit (the frame held, its gaps
settled, the pins held over them), beside the same edit with no pins.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from aohm import FILMS_DIR
from aohm.bench import Result
from aohm.interp import live
from aohm.io.film import load_film, save_film

FRAMES, EVERY = 10_000, 10


def live_film(frames: int = FRAMES, every: int = EVERY):
    """``frames`` frames, a key every ``every``, the keys of march.film in turn, evaluated."""
    march = load_film(FILMS_DIR / "march.film")
    keys = march.take(np.flatnonzero(march.keys))
    n_keys = (frames - 1) // every + 1
    poses = keys.take(np.arange(n_keys) % len(keys), keys=True)
    rows = np.minimum(np.arange(frames) // every, n_keys - 1)
    film = poses.take(rows, keys=(np.arange(frames) % every == 0))
    film.baked[:] = False
    return live.evaluate(film)


def _layer_figures(film) -> list[Result]:
    from aohm.interp.layers import layer_of_edit, set_layers

    sk = film.skeleton
    film = film.copy()
    before = film.load_frame(5001)
    after = before.copy()
    for name, d in (("RSHOULDER", 30.0), ("LSHOULDER", -25.0), ("UPPERTORSO", 10.0), ("RELBOW", 15.0)):
        after.angles[sk.joint_index(name), 0] += d
    lay = layer_of_edit(film, "bench", before, after, 5001, 4531, 5470, 30)
    set_layers(film, (lay,))
    weights, ms = np.linspace(0.0, 1.0, 41)[1:], []
    for w in weights:
        t0 = time.perf_counter()
        set_layers(film, (lay.with_(weight=float(w)),))
        ms.append((time.perf_counter() - t0) * 1e3)
    kf = np.flatnonzero(film.keys)
    picks = kf[(kf > 4600) & (kf < 5400)][:20]
    edit_ms = []
    for i, f in enumerate(picks):
        pose = film.load_frame(int(f) + 1)
        pose.angles[sk.joint_index("LELBOW"), 0] = 20.0 + 3.0 * i
        film.save_frame(pose, int(f) + 1)
        t0 = time.perf_counter()
        live.settle(film)
        edit_ms.append((time.perf_counter() - t0) * 1e3)
    return [
        Result(
            "live: a layer's weight changed (1 000 frames composed again)",
            float(np.percentile(ms, 90)),
            "ms",
            target="≤ 16 ms",
            note=f"p90 over {len(ms)} weights, median {np.median(ms):.1f} ms; core only "
            "(the window's paint is not in it)",
        ),
        Result(
            "live: one key edit under a layer",
            float(np.median(edit_ms)),
            "ms",
            note=f"p90 {np.percentile(edit_ms, 90):.1f} ms over {len(edit_ms)} keys inside the layer",
        ),
    ]


def _pin_figures(edits: int = 20) -> list[Result]:
    from aohm.interp import pins
    from aohm.io.figure import default_skeleton
    from aohm.model.film import Film
    from aohm.model.pins import make
    from aohm.model.pose import Pose

    sk = default_skeleton()
    pose = Pose.initial(sk)
    film = Film(
        sk,
        np.repeat(pose.root[None], FRAMES, 0),
        np.repeat(pose.angles[None], FRAMES, 0),
        np.arange(FRAMES) % EVERY == 0,
    )
    film.baked[:] = False
    live.evaluate(film)
    plain = film.copy()
    at = {j: forward_place(film, j, 4000) for j in ("LANKLE", "RANKLE")}
    pins.set_pins(film, [make(sk, FRAMES, j, 4001, 5000, p) for j, p in at.items()])
    live.settle(film)
    kf = np.flatnonzero(film.keys)
    picks = kf[(kf > 4050) & (kf < 4950)][:edits]
    step_ms, edit_ms, plain_ms = [], [], []
    for i, f in enumerate(picks):
        for which, ms in ((film, edit_ms), (plain, plain_ms)):
            p = which.load_frame(int(f) + 1)
            p.root = p.root + [0.5, -1.0 - 0.1 * (i % 10), 0.3]
            which.save_frame(p, int(f) + 1)
            if which is film:
                t0 = time.perf_counter()
                pins.hold(film, [int(f)], keys=True)  # one drag step: the frame holds its pins
                step_ms.append((time.perf_counter() - t0) * 1e3)
            t0 = time.perf_counter()
            live.settle(which)
            ms.append((time.perf_counter() - t0) * 1e3)
    return [
        Result(
            "live: a pelvis drag step with both feet pinned",
            float(np.percentile(step_ms, 90)),
            "ms",
            target="≤ 16 ms",
            note=f"p90 over {len(step_ms)} keys, median {np.median(step_ms):.2f} ms; "
            "core only (the window's paint is not in it)",
        ),
        Result(
            "live: one pelvis key edit with both feet pinned, re-evaluation (median)",
            float(np.median(edit_ms)),
            "ms",
            note=f"p90 {np.percentile(edit_ms, 90):.1f} ms; the same edit without pins: median "
            f"{np.median(plain_ms):.1f} ms, p90 {np.percentile(plain_ms, 90):.1f} ms",
        ),
    ]


def forward_place(film, joint: str, row: int) -> np.ndarray:
    from aohm.kinematics.fk import forward

    return forward(film.skeleton, film.roots[[row]], film.angles[[row]]).positions[0, film.skeleton.index[joint]]


def _bytes(film) -> int:
    return sum(v.nbytes for v in film._columns().values())


def run(edits: int = 40) -> list[Result]:
    film = live_film()
    t0 = time.perf_counter()
    live.evaluate(film)
    whole = time.perf_counter() - t0

    kf = np.flatnonzero(film.keys)
    picks = kf[np.linspace(3, len(kf) - 4, edits).astype(int)]
    timed = {}
    for joint, base in (("RELBOW", 20.0), ("RKNEE", 5.0)):
        j = film.skeleton.joint_index(joint)
        ms = timed[joint] = []
        for i, f in enumerate(picks):
            before = film.take([int(f)])
            pose = film.load_frame(int(f) + 1)
            pose.angles[j, 0] = base + 3.0 * (i % 30)
            film.save_frame(pose, int(f) + 1)
            t0 = time.perf_counter()
            live.settle(film, [j], before)  # as the editor's pose edit does
            ms.append((time.perf_counter() - t0) * 1e3)

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "live.film"
        save_film(film, path)
        t0 = time.perf_counter()
        opened = load_film(path)
        bad = live.disagreement(opened)
        opening = time.perf_counter() - t0
    evaluated = film.roots.nbytes + film.angles.nbytes
    edit = [
        Result(
            f"live: one key edit of {joint} θ, re-evaluation (median)",
            float(np.median(ms)),
            "ms",
            target="≤ 3 ms",
            note=f"p90 {np.percentile(ms, 90):.1f} ms over {len(ms)} keys; {FRAMES} frames, "
            f"a key every {EVERY}, spline + stage 2"
            + (
                "; an arm: its stage 1 alone where stage 2 holds no hand it moves"
                if joint == "RELBOW"
                else "; a leg: the whole inbetweener"
            ),
        )
        for joint, ms in timed.items()
    ]
    layers = _layer_figures(film)
    return [
        *edit,
        Result("live: evaluate the whole film", whole, "s", target="≤ 0.5 s", note=f"{FRAMES} frames, {len(kf)} keys"),
        Result(
            "live: open the film (read + check against its keys)",
            opening,
            "s",
            target="≤ 1 s",
            note="agrees with its keys" if bad is None else f"frame {bad[0] + 1} disagrees",
        ),
        Result(
            "live: memory",
            _bytes(film) / evaluated,
            "times the evaluated frames",
            target="≤ 2 times",
            note=f"{_bytes(film) / 2**20:.1f} MiB for {evaluated / 2**20:.1f} MiB of frames",
        ),
        *layers,
        *_pin_figures(),
    ]
