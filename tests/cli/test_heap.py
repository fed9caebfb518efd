"""The process keeps the memory it freed for the next use (aohm/cli/heap.py)."""

from __future__ import annotations

import platform
import subprocess
import sys

import pytest

from aohm.cli import build_parser, heap, main

pytestmark = pytest.mark.skipif(
    not sys.platform.startswith("linux") or platform.libc_ver()[0] != "glibc",
    reason="the malloc thresholds are glibc's",
)

# The shape of an import's temporaries: a block freed under a larger one still alive, then a
# block of a third size. glibc's dynamic policy hands the freed memory back and faults it in
# again on every round.
ROUNDS = """
import resource, sys
import numpy as np
if sys.argv[1] == "fixed":
    from aohm.cli.heap import keep_freed_memory
    assert keep_freed_memory()
def work():
    x = np.ones(1 << 18); y = np.ones(3 << 18); del x; z = np.ones(1 << 19); del y, z
for _ in range(3):
    work()
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
for _ in range(6):
    work()
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def page_faults(policy: str) -> int:
    out = subprocess.run([sys.executable, "-c", ROUNDS, policy], capture_output=True, text=True, check=True)
    return int(out.stdout)


def test_glibc_takes_both_thresholds():
    assert heap.keep_freed_memory()


def test_repeated_work_faults_no_page_in_once_its_memory_is_kept():
    assert page_faults("default") > 1000  # the pattern does hit the dynamic policy
    assert page_faults("fixed") == 0


def test_the_command_fixes_the_thresholds_before_it_does_anything(monkeypatch, capsys):
    calls = []
    monkeypatch.setattr("aohm.cli.keep_freed_memory", lambda: calls.append("heap") or True)
    monkeypatch.setattr("aohm.cli.build_parser", lambda *only: calls.append("parser") or build_parser(*only))
    assert main(["info", "--json"]) == 0
    assert calls == ["heap", "parser"]
    assert '"WAIST"' in capsys.readouterr().out
