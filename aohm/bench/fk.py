"""Forward-kinematics throughput: 100 000 frames of the default figure in one batched call."""

from __future__ import annotations

import numpy as np

from aohm.bench import Result
from aohm.bench.timing import measure_pair
from aohm.io.figure import default_skeleton
from aohm.kinematics.fk import forward, local_rotations
from aohm.model.pose import Pose

FRAMES = 100_000


def naive_forward(skeleton, roots, angles):
    """The 'naive numpy' reference the issue quotes: per-joint 4×4 homogeneous products in order."""
    f, j = angles.shape[:2]
    local = local_rotations(skeleton, angles)
    h = np.zeros((f, j, 4, 4))
    h[..., :3, :3] = local
    h[..., :3, 3] = skeleton.offsets
    h[:, 0, :3, 3] = roots
    h[..., 3, 3] = 1
    world = np.empty_like(h)
    for i in range(j):
        p = skeleton.parents[i]
        world[:, i] = h[:, i] if p < 0 else world[:, p] @ h[:, i]
    return world


def frame_bytes(skeleton) -> float:
    pose = Pose.initial(skeleton)
    return pose.root.nbytes + pose.angles.nbytes + 1


def run() -> list[Result]:
    sk = default_skeleton()
    rng = np.random.default_rng(1)
    j = len(sk)
    angles = np.broadcast_to(sk.rest_state, (FRAMES, j, 3)) + rng.uniform(-20, 20, (FRAMES, j, 3))
    roots = rng.uniform(-100, 100, (FRAMES, 3))
    # the naive chain in the same loop as ours, so the ratio is of two runs on the same machine
    t, t_naive = measure_pair(lambda: forward(sk, roots, angles), lambda: naive_forward(sk, roots, angles), repeat=5)
    n = FRAMES * j
    return [
        Result(
            "fk joint transforms per second (100k frames × 18 joints)",
            n / t.min,
            "transforms/s",
            "naive numpy 4×4 chain",
            n / t_naive.min,
            t_naive.min / t.min,
            target="≥ 5e6",
            median=n / t.median,
            peer_median=n / t_naive.median,
        ),
        Result.timed("fk time for 100k frames", t, "ms", 1e3),
        Result("stored frame size", frame_bytes(sk), "bytes", target="≤ 512"),
    ]
