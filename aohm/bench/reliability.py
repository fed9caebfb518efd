"""Reliability figures: how fast the readers refuse what they should, and
what a kill costs.

- **reader fuzzing**: cases per second of a random-mutation loop over the shipped films, the
  figure, a BVH and a path file (the edits of tests/fuzz/mutations.py, extreme floats included,
  drawn by ``random`` instead of hypothesis), each read or refused with a message; any other
  exception is counted and should be 0.
- **a 2 GB file refused**: a fresh ``aohm info`` on a 1.9 GB sparse file of NUL bytes and on one
  over the 2 GiB budget: peak resident memory of that process and its wall time (targets from
  the issue: ≤ 100 MB, ≤ 1 s).
- **kill -9 during saves**: 100 saves of the walk film, each killed at a random moment; the
  time the loop takes and how many times the film was left unreadable or neither the old nor
  the new one (target 0).
"""

from __future__ import annotations

import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from aohm import DATA_DIR
from aohm.bench import Result
from aohm.errors import AohmError

ROOT = DATA_DIR.parent
FUZZ_SECONDS = 1.0
KILLS = 100
EXTREME = [
    b"1e12",
    b"-1e12",
    b"1e13",
    b"-1e13",
    b"1e200",
    b"1e308",
    b"-1.79e308",
    b"36000",
    b"36000.5",
    b"nan",
    b"inf",
    b"-0",
    b"4.9e-324",
    b"1" + b"0" * 5000,
    b"\x00",
    b"\xff",
    b"99999999999999999999",
]
_NUMBER = re.compile(rb"-?\d+(\.\d+)?([eE][-+]?\d+)?")


def _mutate(rng: random.Random, data: bytes) -> bytes:
    for _ in range(rng.randint(1, 4)):
        kind = rng.choice(["flip", "insert", "delete", "number", "number", "line-numbers", "drop-line"])
        n = len(data)
        i = rng.randrange(n + 1)
        word = rng.choice(EXTREME)
        if kind == "flip" and n:
            k = rng.randrange(n)
            data = data[:k] + bytes([data[k] ^ (1 << rng.randrange(8))]) + data[k + 1 :]
        elif kind == "insert":
            data = data[:i] + word + data[i:]
        elif kind == "delete":
            data = data[:i] + data[i + rng.randrange(64) :]
        elif kind in ("number", "line-numbers", "drop-line"):
            lines = data.split(b"\n")
            k = rng.randrange(len(lines))
            if kind == "drop-line":
                del lines[k]
            elif kind == "line-numbers":
                lines[k] = _NUMBER.sub(lambda _: word, lines[k])
            else:
                found = list(_NUMBER.finditer(data))
                if found:
                    m = rng.choice(found)
                    data = data[: m.start()] + word + data[m.end() :]
                    continue
            data = b"\n".join(lines)
    return data


def _readers():
    from aohm.io.bvh import capture_film
    from aohm.io.bvh_export import bvh_text
    from aohm.io.bvh_parse import parse_bvh
    from aohm.io.figure import build_skeleton, default_skeleton
    from aohm.io.film import load_film, parse_film
    from aohm.io.path_file import parse_paths
    from aohm.io.text import decode_text

    wave = load_film(ROOT / "films" / "wave.film")
    sk = default_skeleton()
    path_seed = (
        b"AOHM-PATH 1\npath LANKLE from 1\n  start tangent 0 40 60\n  point 9 14 25 tangent 0 0 60\n"
        b"  end tangent 0 -40 60\n"
    )
    return {
        "film": ((ROOT / "films" / "wave.film").read_bytes(), lambda d: parse_film(decode_text(d, "f.film"), "f.film")),
        "figure": (
            (DATA_DIR / "joint.file").read_bytes(),
            lambda d: build_skeleton(decode_text(d, "joint.file"), "joint.file"),
        ),
        "bvh": (bvh_text(wave).encode(), lambda d: capture_film(parse_bvh(decode_text(d, "f.bvh"), "f.bvh"), "f.bvh")),
        "path": (path_seed, lambda d: parse_paths(decode_text(d, "f.path"), "f.path", sk)),
    }


def _fuzz() -> list[Result]:
    out = []
    rng = random.Random(27)
    with np.errstate(all="ignore"):  # the readers guard their own sums; a warning is no failure here
        for name, (seed, read) in _readers().items():
            cases = refused = other = 0
            t0 = time.perf_counter()
            while time.perf_counter() - t0 < FUZZ_SECONDS:
                data = _mutate(rng, seed)
                try:
                    read(data)
                except AohmError:
                    refused += 1
                except Exception:  # noqa: BLE001 - counted: a reader must raise only typed errors
                    other += 1
                cases += 1
            dt = time.perf_counter() - t0
            out.append(
                Result(
                    f"fuzzing the {name} reader",
                    cases / dt,
                    "cases/s",
                    note=f"{cases} cases: {cases - refused - other} read, {refused} refused with a "
                    f"message, {other} other exceptions",
                )
            )
    return out


def _refusal(path: Path) -> tuple[float, float, int, str]:
    """(peak resident MB, wall seconds, exit status, stderr) of ``aohm info PATH`` in a fresh process."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), *sys.path])}
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-m", "aohm", "info", str(path)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env
    )
    err = proc.stderr.read().decode("utf-8", "replace")
    _, status, usage = os.wait4(proc.pid, 0)
    dt = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    return usage.ru_maxrss / 1024.0, dt, proc.returncode, err.strip()


def _baseline() -> tuple[float, float, int, str]:
    """Peak MB and seconds of ``aohm info`` on a small film: what any command costs to start."""
    return _refusal(ROOT / "films" / "wave.film")


def _big_files() -> list[Result]:
    from aohm.policy import MAX_FILE_BYTES

    out = []
    base_mb, base_s, _, _ = _baseline()
    with tempfile.TemporaryDirectory() as d:
        for label, size, head in (
            ("a 1.9 GB sparse .film of NUL bytes", 1900 * 1024**2, b""),
            ("a .film over the 2 GiB budget", MAX_FILE_BYTES + 1, b"AOHM-FILM 2\n"),
        ):
            path = Path(d) / "big.film"
            with open(path, "wb") as f:
                f.write(head)
                f.truncate(size)
            mb, s, code, err = _refusal(path)
            path.unlink()
            note = (
                f"exit {code}: {err.splitlines()[-1][:90] if err else ''}; aohm info on wave.film: "
                f"{base_mb:.0f} MB, {base_s:.2f} s"
            )
            out.append(Result(f"refusing {label}: peak memory", mb, "MB", target="≤ 100 MB", note=note))
            out.append(Result(f"refusing {label}: time", s, "s", target="≤ 1 s"))
    return out


def _kill_loop() -> list[Result]:
    if not hasattr(os, "fork"):
        return [Result("kill -9 during saves", None, "s", skipped="needs os.fork (POSIX)")]
    from aohm.io.film import load_film, save_film

    walk = load_film(ROOT / "films" / "walk.film")
    other = walk.copy()
    other.roots[:, 0] += 1.0
    corrupt = 0
    rng = random.Random(27)
    with tempfile.TemporaryDirectory() as d:
        target = Path(d) / "walk.film"
        save_film(walk, target)
        t0 = time.perf_counter()
        for k in range(KILLS):
            film = other if k % 2 else walk
            pid = os.fork()
            if pid == 0:  # the child saves as fast as it can until it is killed
                try:
                    while True:
                        save_film(film, target)
                finally:
                    os._exit(0)
            time.sleep(rng.uniform(0.0, 0.05))
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            try:
                back = load_film(target)
                ok = any(
                    np.array_equal(back.roots, f.roots) and np.array_equal(back.angles, f.angles) for f in (walk, other)
                )
            except AohmError:
                ok = False
            corrupt += not ok
        dt = time.perf_counter() - t0
        left = len([p for p in Path(d).iterdir() if p.name != "walk.film"])
    return [
        Result(
            f"kill -9 during {KILLS} saves: time",
            dt,
            "s",
            note=f"{left} temporar{'y' if left == 1 else 'ies'} left at the end",
        ),
        Result(f"kill -9 during {KILLS} saves: corrupt films", corrupt, "films", target="≤ 0 films"),
    ]


def run() -> list[Result]:
    return [*_fuzz(), *_big_files(), *_kill_loop()]
