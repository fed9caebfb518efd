"""How fast the command starts: ``aohm info`` from launch to its first line of output, beside a
Python that only imports numpy (the floor every command that reads a figure pays), in the
same loop.

Each round starts a fresh interpreter for each of the three (``python -c "import numpy"``,
``aohm info``, ``aohm --help``) in turn, so a burst of load elsewhere slows all of them alike;
the figure is the fastest round and the median shows the noise (aohm.bench.timing). The
clock stops at the first line the child prints, not at its exit: that is what a person or a
script waiting for the answer sees. The children import this very copy of the package (its
folder first on PYTHONPATH) and run in an empty folder.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from aohm.bench import Result
from aohm.bench.timing import Timing

ROUNDS = 15  # after one warm-up round (the first start reads every file from disk)
NUMPY_ONLY = ("-c", "import numpy; print('numpy')")


def first_line_seconds(
    args: Sequence[str], cwd: str, env: dict[str, str], clock: Callable[[], float] = time.perf_counter
) -> float:
    """Seconds from starting ``python ARGS`` to the first line it prints (it then runs to its end)."""
    t0 = clock()
    child = subprocess.Popen(
        [sys.executable, *args], cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True
    )
    assert child.stdout is not None  # stdout=PIPE
    line = child.stdout.readline()
    seconds = clock() - t0
    child.stdout.read()
    if child.wait() != 0 or not line:
        raise RuntimeError(f"'python {' '.join(args)}' failed (status {child.returncode})")
    return seconds


def child_env() -> dict[str, str]:
    """The environment with this package's folder first on PYTHONPATH."""
    here = str(Path(__file__).resolve().parents[2])
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([here, *filter(None, [env.get("PYTHONPATH")])])
    return env


def interleaved(
    commands: Sequence[Sequence[str]], rounds: int = ROUNDS, one: Callable[[Sequence[str]], float] | None = None
) -> list[Timing]:
    """A Timing per command, each round running every command once in turn (after a warm-up)."""
    with tempfile.TemporaryDirectory() as cwd:
        env = child_env()
        run = one or (lambda args: first_line_seconds(args, cwd, env))
        for args in commands:  # warm-up: the first start of each reads its files from disk
            run(args)
        runs: list[list[float]] = [[] for _ in commands]
        for _ in range(rounds):
            for i, args in enumerate(commands):
                runs[i].append(run(args))
    return [Timing(float(np.min(r)), float(np.median(r))) for r in runs]


def run() -> list[Result]:
    try:
        numpy_only, info, help_ = interleaved([NUMPY_ONLY, ("-m", "aohm", "info"), ("-m", "aohm", "--help")])
    except (RuntimeError, OSError) as e:  # a child that did not start or failed: said, not a traceback
        return [Result("start: aohm info, to its first line", None, "ms", skipped=str(e))]
    over = info.min - numpy_only.min
    return [
        Result.timed("start: python importing numpy, to its first line", numpy_only, "ms", 1e3),
        Result.timed(
            "start: aohm info, to its first line",
            info,
            "ms",
            1e3,
            peer="python -c 'import numpy'",
            peer_timing=numpy_only,
            target="≤ 250 ms",
            note=f"{over * 1e3:.0f} ms more than numpy alone; fastest of {ROUNDS} rounds",
        ),
        Result.timed("start: aohm --help (every subcommand's parser), to its first line", help_, "ms", 1e3),
    ]
