"""A film too big for memory: interpolation refuses, before allocating, a film that would not fit
its memory budget, and says how many frames would."""

from __future__ import annotations

import re

import pytest

from aohm import DATA_DIR
from aohm.interp import InterpolationError, inbetween
from aohm.interp.timing import check_memory, layout
from aohm import policy
from aohm.io.film import load_film

WALK = DATA_DIR.parent / "films" / "walk.film"


def _fit(joints: int) -> int:
    return policy.INTERPOLATION_MEMORY_BYTES // (joints * policy.INTERPOLATION_BYTES_PER_JOINT_FRAME)


def test_the_walk_with_62000_inbetweens_is_refused_up_front():
    """The reproducer: 16 gaps x 62 000 inbetweens is within the 1 M-frame cap but not memory."""
    film = load_film(WALK)
    with pytest.raises(InterpolationError) as e:
        inbetween(film, 62000)
    m = re.search(r"at most (\d+) frames fit", str(e.value))
    assert m and int(m.group(1)) == _fit(len(film.skeleton))


@pytest.mark.parametrize("joints", [1, 18, 300])
def test_the_budget_edge(joints):
    fit = _fit(joints)
    check_memory(fit, joints)  # exactly what fits is allowed
    with pytest.raises(InterpolationError, match=f"at most {fit} frames fit"):
        check_memory(fit + 1, joints)


def test_layout_checks_before_building_its_arrays():
    with pytest.raises(InterpolationError, match="MB"):
        layout([_fit(18)], joints=18)  # + 2 key-frames: over the budget
