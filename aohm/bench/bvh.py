"""BVH speed: import plus world positions of every frame, against bvhio in the same run.

Inputs: ``walk_23joints_xyz.bvh`` (1064 frames, 23 joints) from tests/data/bvh (its notice in
NOTICE.md there), and a 10 MB capture made by repeating its frames. The peer is bvhio's
``readAsHierarchy`` followed by ``loadPose`` and ``PositionWorld`` of every joint in every frame,
the way that library gives world positions. Targets: ≥ 20× faster than bvhio, a
10 MB file imported in ≤ 1 s.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from aohm.bench import Result
from aohm.bench.timing import measure, measure_pair
from aohm.io.bvh import load_bvh
from aohm.io.bvh_export import save_bvh
from aohm.kinematics.fk import forward_film
from aohm.model.film import Film
from aohm.model.skeleton import Skeleton

#: The real motion captures of a source checkout (tests/data/bvh; an installed copy has no tests,
#: so the figures that need them are skipped there, with the reason).
BVH_DIR = Path(__file__).resolve().parents[2] / "tests" / "data" / "bvh"
#: Why a figure that needs a capture was not measured.
NO_CAPTURES = "the captures of tests/data/bvh ship with a source checkout only"
WALK = "walk_23joints_xyz.bvh"
BIG_BYTES = 10 * 1024 * 1024


def import_with_positions(path):
    film = load_bvh(path)
    return forward_film(film).positions


def six_channel_capture(src: Path, folder: Path) -> Path:
    """``src`` written with six channels on every joint (position channels below the
    root), each joint sliding a few cm about its offset, so the import keeps a shift per joint."""
    film = load_bvh(src)
    sk = film.skeleton
    specs = [dataclasses.replace(s, motions=tuple(dict.fromkeys(s.motions + ("translation",)))) for s in sk.specs]
    moving = Skeleton(specs, source=sk.source)
    moving.segment_shapes = sk.segment_shapes
    t = np.arange(len(film))[:, None, None]
    shifts = 2.0 * np.sin(0.05 * t + np.arange(len(sk))[None, :, None] + np.arange(3)[None, None, :])
    out = folder / "six_channels.bvh"
    save_bvh(Film(moving, film.roots, film.angles, film.keys, film.fps, "embedded", shifts=shifts), out)
    return out


def bvhio_with_positions(path):
    import bvhio  # deferred: the optional peer (pip install '.[bench]'); run() checks it is there

    root = bvhio.readAsHierarchy(str(path))
    joints = [j for j, _, _ in root.layout()]
    out = []
    for f in range(len(root.Keyframes)):
        root.loadPose(f)
        out.append([tuple(j.PositionWorld) for j in joints])
    return out


def big_capture(src: Path, folder: Path) -> Path:
    """A ≥ 10 MB BVH: the hierarchy of ``src`` with its frames repeated."""
    text = src.read_text()
    head, _, rest = text.partition("MOTION")
    lines = rest.strip().splitlines()
    frames = [ln for ln in lines[2:] if ln.strip()]
    block = "\n".join(frames) + "\n"
    copies = -(-BIG_BYTES // len(block))
    out = folder / "big.bvh"
    out.write_text(f"{head}MOTION\nFrames: {len(frames) * copies}\n{lines[1]}\n" + block * copies)
    return out


def run() -> list[Result]:
    walk = BVH_DIR / WALK
    if not walk.exists():
        return [Result("bvh import", None, "s", skipped=f"{walk} not found ({NO_CAPTURES})")]
    results = []
    try:
        import bvhio  # noqa: F401  (deferred: the optional peer; its absence skips the comparison)

        peer_name = "bvhio readAsHierarchy + loadPose/PositionWorld per frame"
    except ImportError:
        peer_name = None

    def timed(name, path):
        """Ours, and bvhio in the same loop when it is installed (the ratio of the two minima)."""
        ours = lambda: import_with_positions(path)
        if peer_name is None:
            return Result.timed(name, measure(ours, repeat=7), "ms", 1e3, "bvhio (not installed)", target="ratio ≥ 20")
        mine, theirs = measure_pair(ours, lambda: bvhio_with_positions(path), repeat=5)
        return Result.timed(name, mine, "ms", 1e3, peer_name, theirs, target="ratio ≥ 20")

    results.append(timed(f"import {WALK} (1064 frames) + world positions of all frames", walk))
    with tempfile.TemporaryDirectory() as tmp:
        six = six_channel_capture(walk, Path(tmp))
        results.append(timed(f"import {WALK} with 6 channels on every joint + world positions", six))
        big = big_capture(walk, Path(tmp))
        size = big.stat().st_size / 1e6
        results.append(
            Result.timed(
                f"import of a {size:.1f} MB BVH ({WALK} frames repeated)",
                measure(lambda: load_bvh(big), repeat=3),
                "s",
                target="≤ 1 s",
            )
        )
        results.append(
            Result.timed(
                f"import of the {size:.1f} MB BVH + world positions of all frames",
                measure(lambda: import_with_positions(big), repeat=3),
                "s",
            )
        )
        film = load_bvh(walk)
        out = Path(tmp) / "out.bvh"
        results.append(
            Result.timed(f"export of {WALK} (1064 frames)", measure(lambda: save_bvh(film, out), repeat=5), "ms", 1e3)
        )
    return results
