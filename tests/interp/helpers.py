"""Helpers for the inbetweening tests: random in-limit poses and small key films."""

from __future__ import annotations

import numpy as np

from aohm.model.film import Film
from aohm.model.pose import limit_mask


def in_limit_states(skeleton, rng, count: int, spread: float = 60.0) -> np.ndarray:
    """(count, J, 3) states drawn around the rest state and kept only when inside the limits
    (rejection sampling with the core's ``JointLimits.inside``, checked with ``limit_mask``).
    Many tries at once per joint, so a wide spread costs a few array passes, not hundreds."""
    j = len(skeleton)
    out = np.broadcast_to(skeleton.rest_state, (count, j, 3)).copy()
    for i in range(j):
        free = skeleton.free[i]
        todo = np.arange(count)
        for _ in range(50):
            if len(todo) == 0:
                break
            tries = 40
            trial = np.broadcast_to(skeleton.rest_state[i], (len(todo) * tries, 3)).copy()
            trial[:, free] = skeleton.rest_state[i, free] + rng.uniform(
                -spread, spread, (len(trial), int(free.sum())))
            ok = skeleton.limits[i].inside(trial).reshape(len(todo), tries)   # the core's own test
            hit = ok.any(axis=1)
            first = np.argmax(ok, axis=1)
            out[todo[hit], i] = trial.reshape(len(todo), tries, 3)[hit, first[hit]]
            todo = todo[~hit]
    assert limit_mask(skeleton, out).all()
    return out


def key_film(skeleton, angles, roots=None) -> Film:
    angles = np.asarray(angles, float)
    if roots is None:
        roots = np.broadcast_to(skeleton.rest_root(), (len(angles), 3))
    return Film(skeleton, np.array(roots, float), angles, np.ones(len(angles), bool))
