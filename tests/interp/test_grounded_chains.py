"""Chains of system commands as the animator makes them: stand, then each command
applied to the pose the last one left (``aohm apply --append``), 10 inbetweens.

Every ordered pair: no key and no inbetween more than 0.5 cm under the floor, no pop, and a foot
standing on the floor at both keys of a gap (in the same place) stays on it within 0.5 cm.
Triples (a fixed sample here; ``aohm bench motion`` runs all 4 096): the same, and stage 2 adds
no pop the keys' own inbetweens (stage 1) do not already have."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from aohm.interp import inbetween
from aohm.interp.check import check_film
from aohm.interp.contacts import contacts
from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.pose import Pose
from aohm.motion.command import apply_command
from aohm.motion.library import load_library

LIB, _ = load_library(user_path=False)
NAMES = LIB.system_names()
MARGIN = 0.5


@pytest.fixture(scope="module")
def chain_pose(skeleton):
    cache = {(): Pose.initial(skeleton)}

    def pose(chain):
        if chain not in cache:
            cache[chain] = apply_command(skeleton, pose(chain[:-1]), LIB.get(chain[-1]), LIB).pose
        return cache[chain]

    return pose


def _film(skeleton, chain_pose, chain):
    poses = [chain_pose(tuple(chain[:i])) for i in range(len(chain) + 1)]
    return Film(skeleton, np.stack([p.root for p in poses]), np.stack([p.angles for p in poses]))


def _floor_and_support(skeleton, out):
    """Problems with the floor and with feet that stood: [] when there are none."""
    posed = forward(skeleton, out.roots, out.angles)
    every = np.minimum(posed.positions[..., 1].min(axis=1), posed.effectors[..., 1].min(axis=1))
    problems = []
    if every.min() < -MARGIN:
        problems.append(f"{-every.min():.2f} cm under the floor at frame {int(np.argmin(every)) + 1}")
    keys = np.flatnonzero(out.keys)
    for c in (c for c in contacts(skeleton) if c.foot):
        limb = c.limb
        low = np.minimum(posed.positions[:, limb.end, 1], posed.effectors[:, c.effector, 1])
        toe = posed.effectors[:, c.effector]
        for a, b in zip(keys[:-1], keys[1:]):
            stood = abs(low[a]) <= MARGIN and abs(low[b]) <= MARGIN and np.linalg.norm(toe[b] - toe[a]) <= 1.0
            if stood and np.abs(low[a : b + 1]).max() > MARGIN:
                problems.append(
                    f"{c.name} leaves the floor between frames {a + 1} and {b + 1} "
                    f"(up to {np.abs(low[a : b + 1]).max():.2f} cm)"
                )
    return problems


def test_every_ordered_pair_stands_on_the_floor_without_pops(skeleton, chain_pose):
    bad = []
    for chain in itertools.product(NAMES, repeat=2):
        out, _ = inbetween(_film(skeleton, chain_pose, chain), 10)
        problems = _floor_and_support(skeleton, out)
        counts = check_film(out).counts()
        problems += [f"{k} ×{n}" for k, n in counts.items() if n and k != "balance"]
        if problems:
            bad.append((chain, problems))
    assert not bad, bad[:5]


def _spiked(film) -> set:
    return {(tuple(g.keys), f.what) for g in check_film(film).gaps for f in g.flags if f.kind == "spike"}


def test_triples_stand_on_the_floor_without_pops(skeleton, chain_pose):
    rng = np.random.default_rng(24)
    triples = [tuple(rng.choice(NAMES, 3)) for _ in range(48)]
    triples += [
        ("CROUCH", "JUMP-TAKEOFF", "CROUCH"),
        ("KNEEL", "STAND", "KNEEL"),
        ("SIT", "KNEEL", "CROUCH"),
        ("KNEEL", "JUMP-TAKEOFF", "STEP-RIGHT"),  # a wide shoulder swing after a hold
        ("CROUCH", "KNEEL", "BOW"),
    ]  # the ankle through straight, the toe down
    bad = []
    for chain in triples:
        film = _film(skeleton, chain_pose, chain)
        out, _ = inbetween(film, 10)
        loose, _ = inbetween(film, 10, stage2=False)
        problems = _floor_and_support(skeleton, out)
        kinds = {k for k, n in check_film(out).counts().items() if n}
        problems += list(kinds - {"balance"})
        gaps = {g for g, _ in _spiked(out)}
        problems += [f"stage 2 pops in gap {g}" for g in gaps - {g for g, _ in _spiked(loose)}]
        if problems:
            bad.append((chain, problems))
    assert not bad, bad[:5]
