"""Helpers for the inbetweening tests: random in-limit poses and small key films."""

from __future__ import annotations

import numpy as np

from aohm.io.bvh import load_bvh
from aohm.io.units import scaled_film
from aohm.model.film import Film
from aohm.model.pose import joint_limit_mask, limit_mask, random_in_limit_states
from aohm.model.rotation import direction, polar_angles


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


def great_circle_inside(skeleton, j, a0, a1, n):
    """Whether the great-circle swing from state a0 to a1 (ψ linear), at n inbetweens, stays
    inside joint j's limits (hand-worked slerp; where it does not, the swing is rerouted)."""
    d0, d1 = (direction(*np.radians(a[:2])) for a in (a0, a1))
    w = np.arccos(np.clip(d0 @ d1, -1, 1))
    u = np.arange(1, n + 1) / (n + 1)
    if np.sin(w) < 1e-6:
        return False
    v = (np.sin((1 - u) * w)[:, None] * d0 + np.sin(u * w)[:, None] * d1) / np.sin(w)
    t, p = polar_angles(v)
    states = np.stack([np.degrees(t), np.degrees(p), a0[2] + u * (a1[2] - a0[2])], axis=-1)
    return bool(joint_limit_mask(skeleton, j, states).all())


def walk_keyed_every(bvh_dir, k: int) -> Film:
    """The walking capture in cm (free 3-axis legs) with every k-th frame (and the last) a key."""
    walk = scaled_film(load_bvh(bvh_dir / "walk_23joints_xyz.bvh"), 2.54)  # inches → cm
    keys = np.zeros(len(walk), bool)
    keys[::k] = True
    keys[-1] = True
    return Film(walk.skeleton, walk.roots, walk.angles, keys, walk.fps, walk.figure)
