"""Forward-kinematics throughput: 100 000 frames of the default figure in one batched call."""

from __future__ import annotations

import numpy as np

from aohm.bench import Result, median_time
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
    t = median_time(lambda: forward(sk, roots, angles), repeat=5)
    t_naive = median_time(lambda: naive_forward(sk, roots, angles), repeat=3)
    rate = FRAMES * j / t
    rate_naive = FRAMES * j / t_naive
    return [
        Result("fk joint transforms per second (100k frames × 18 joints)", rate, "transforms/s",
               "naive numpy 4×4 chain", rate_naive, rate / rate_naive, target="≥ 5e6"),
        Result("fk time for 100k frames", t * 1e3, "ms"),
        Result("stored frame size", frame_bytes(sk), "bytes", target="≤ 512"),
    ]
