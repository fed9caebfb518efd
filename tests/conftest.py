"""Shared test fixtures. Real captures, made by other people with real capture systems, are in
tests/data/bvh with their licences (NOTICE.md there; docs/design.md section 5)."""

from __future__ import annotations

import os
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


#: The skips a run may have: the opt-in fuzz seeds (``pytest --fuzz`` runs them). With
#: AOHM_STRICT_SKIPS=1 (set by .ci/run) any other skip fails the run, so that a test which stops
#: running on a fresh clone — missing data, a missing library, no display — is noticed.
OPT_IN_SKIPS = ("a --fuzz seed",)
_unexpected_skips: list[str] = []


def _skip_reason(report) -> str:
    longrepr = report.longrepr
    reason = longrepr[2] if isinstance(longrepr, tuple) and len(longrepr) == 3 else str(longrepr)
    return reason.removeprefix("Skipped: ")


def _note_skip(report) -> None:
    if report.skipped and not hasattr(report, "wasxfail"):
        reason = _skip_reason(report)
        if not reason.startswith(OPT_IN_SKIPS):
            _unexpected_skips.append(f"{report.nodeid}: {reason}")


def pytest_runtest_logreport(report):
    _note_skip(report)


def pytest_collectreport(report):
    _note_skip(report)  # a whole module skipped (importorskip at its top)


def pytest_terminal_summary(terminalreporter):
    if _unexpected_skips and os.environ.get("AOHM_STRICT_SKIPS") == "1":
        terminalreporter.section("unexpected skips (AOHM_STRICT_SKIPS=1)")
        for line in _unexpected_skips:
            terminalreporter.line(line)


def pytest_sessionfinish(session, exitstatus):
    if _unexpected_skips and os.environ.get("AOHM_STRICT_SKIPS") == "1" and exitstatus == 0:
        session.exitstatus = 1


def pytest_addoption(parser):
    parser.addoption(
        "--fuzz",
        action="store_true",
        default=False,
        help="the long fuzzing run: at least 10 000 mutated files per parser (tests/fuzz)",
    )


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
