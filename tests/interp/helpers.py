"""Helpers for the inbetweening tests: random in-limit poses and small key films."""

from __future__ import annotations

import numpy as np

from aohm.model.film import Film
from aohm.model.pose import limit_mask


def in_limit_states(skeleton, rng, count: int, spread: float = 60.0) -> np.ndarray:
    """(count, J, 3) states drawn around the rest state and kept only when inside the limits
    (rejection sampling, checked with the core's ``limit_mask``)."""
    j = len(skeleton)
    out = np.broadcast_to(skeleton.rest_state, (count, j, 3)).copy()
    for i in range(j):
        free = skeleton.free[i]
        todo = np.arange(count)
        for _ in range(500):
            if len(todo) == 0:
                break
            trial = out[todo, i].copy()
            trial[:, free] = skeleton.rest_state[i, free] + rng.uniform(-spread, spread, (len(todo), int(free.sum())))
            ok = limit_mask(skeleton, _with(skeleton, i, trial))[:, i]
            out[todo[ok], i] = trial[ok]
            todo = todo[~ok]
    assert limit_mask(skeleton, out).all()
    return out


def _with(skeleton, i, states):
    a = np.broadcast_to(skeleton.rest_state, (len(states),) + skeleton.rest_state.shape).copy()
    a[:, i] = states
    return a


def key_film(skeleton, angles, roots=None) -> Film:
    angles = np.asarray(angles, float)
    if roots is None:
        roots = np.broadcast_to(skeleton.rest_root(), (len(angles), 3))
    return Film(skeleton, np.array(roots, float), angles, np.ones(len(angles), bool))
