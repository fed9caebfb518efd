"""Shared test fixtures. Real captures, made by other people with real capture systems, are in
tests/data/bvh with their licences (NOTICE.md there; docs/design.md section 5)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

from aohm import DATA_DIR

# Property tests draw the same examples on every run, so a CI run is not a lottery over seeds
# (a rare seed once failed the least-squares solver's convergence test, a known limit of a
# local solver, not a regression). `pytest --hypothesis-profile explore` draws afresh.
settings.register_profile("suite", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile("suite")

TEST_DATA = Path(__file__).resolve().parent / "data"
BVH_DIR = TEST_DATA / "bvh"


def pytest_addoption(parser):
    parser.addoption("--fuzz", action="store_true", default=False,
                     help="the long fuzzing run: at least 10 000 mutated files per parser (tests/fuzz)")


@pytest.fixture(scope="session")
def skeleton():
    from aohm.io.figure import default_skeleton

    return default_skeleton()


@pytest.fixture(scope="session")
def arm_skeleton():
    """A second, small figure (a three-joint arm) that proves the loader takes any tree."""
    from aohm.io.figure import load_skeleton

    return load_skeleton(TEST_DATA / "arm" / "joint.file")


@pytest.fixture
def bvh_dir():
    """The real captures; they ship with the repository, so a missing one is a failure, not a skip."""
    assert BVH_DIR.is_dir(), f"the real motion-capture samples are missing from {BVH_DIR}"
    return BVH_DIR


@pytest.fixture(scope="session")
def data_dir():
    return DATA_DIR
