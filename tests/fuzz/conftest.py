"""The fuzz runs report how many cases each parser met, so a run that tested nothing shows."""

from __future__ import annotations

import pytest

from .mutations import COUNTS

SHORT_CASES = 60  # every run of the suite
LONG_CASES = 10_000  # with `pytest --fuzz`


@pytest.fixture
def fuzz_cases(request) -> int:
    return LONG_CASES if request.config.getoption("--fuzz") else SHORT_CASES


def pytest_terminal_summary(terminalreporter):
    if not COUNTS:
        return
    terminalreporter.section("fuzzing: cases per parser")
    for name, c in sorted(COUNTS.items()):
        total = c["accepted"] + c["refused"]
        terminalreporter.write_line(
            f"{name:<14} {total:>7} cases: {c['accepted']:>6} read, {c['refused']:>6} refused with a message"
        )
