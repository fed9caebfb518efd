"""Helpers for the inbetweening tests: random in-limit poses and small key films."""

from __future__ import annotations

import numpy as np

from aohm.model.film import Film
from aohm.model.pose import limit_mask, random_in_limit_states


def in_limit_states(skeleton, rng, count: int, spread: float = 60.0) -> np.ndarray:
    """(count, J, 3) in-limit states around the rest state (the core's rejection sampler),
    checked with ``limit_mask``."""
    out = random_in_limit_states(skeleton, count, rng, spread)
    assert limit_mask(skeleton, out).all()
    return out


def key_film(skeleton, angles, roots=None) -> Film:
    angles = np.asarray(angles, float)
    if roots is None:
        roots = np.broadcast_to(skeleton.rest_root(), (len(angles), 3))
    return Film(skeleton, np.array(roots, float), angles, np.ones(len(angles), bool))
