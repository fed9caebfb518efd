"""Atomic saves: a legal long name can be saved, and what a killed
save leaves behind is removed by the next successful save of the same target, never a
temporary a running save still holds."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

from aohm.io.atomic import remove_stale_temporaries, stale_temporaries, temp_prefix, write_atomic


def _name_max(folder) -> int:
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        return 255


def test_a_250_character_name_can_be_saved(tmp_path):
    name = "w" * (min(_name_max(tmp_path), 255) - 5) + ".film"
    target = tmp_path / name
    write_atomic(target, "first")
    write_atomic(target, "second")
    assert target.read_text() == "second"
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_long_and_short_names_have_distinct_temporary_prefixes(tmp_path):
    long_a = tmp_path / ("a" * 240 + "1.film")
    long_b = tmp_path / ("a" * 240 + "2.film")
    assert temp_prefix(long_a) != temp_prefix(long_b)
    assert temp_prefix(tmp_path / "walk.film") == ".walk.film."


KILLED_SAVE = """
import os, sys, time
import aohm.io.atomic as atomic
def stuck(src, dst):
    print("writing", flush=True)
    time.sleep(600)
atomic.os.replace = stuck
atomic.write_atomic(sys.argv[1], "half of a film")
"""


def _killed_save(target) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-c", KILLED_SAVE, str(target)],
        stdout=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)},
    )
    try:
        assert proc.stdout.readline().strip() == "writing"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(30)


@pytest.mark.parametrize("name", ["walk.film", "l" * 240 + ".film"])
def test_the_next_save_removes_what_a_killed_save_left(tmp_path, name):
    target = tmp_path / name
    write_atomic(target, "the good film")
    _killed_save(target)
    left = [p for p in tmp_path.iterdir() if p != target]
    assert len(left) == 1 and left[0].name.startswith(temp_prefix(target))
    assert target.read_text() == "the good film"  # the kill lost nothing
    other = tmp_path / "other.film"
    write_atomic(other, "x")  # another target's save leaves it alone
    assert left[0].exists()
    write_atomic(target, "saved again")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([name, "other.film"])


@pytest.mark.skipif(sys.platform == "win32", reason="advisory locks are POSIX")
def test_a_temporary_a_running_save_holds_is_not_stale(tmp_path):
    import fcntl

    target = tmp_path / "walk.film"
    held = tmp_path / (temp_prefix(target) + "abcd1234.tmp")
    loose = tmp_path / (temp_prefix(target) + "zzzz9999.tmp")
    held.write_text("being written")
    loose.write_text("left by a crash")
    (tmp_path / (temp_prefix(target) + "notmine.tmp")).write_text("not a temporary name")
    fd = os.open(held, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        assert stale_temporaries(target) == [loose]
        assert remove_stale_temporaries(target) == 1
        assert held.exists() and not loose.exists()
    finally:
        os.close(fd)
    assert remove_stale_temporaries(target) == 1 and not held.exists()


# --- only what this program wrote is cleaned up ------------------------------
def test_a_folder_of_a_temporary_name_is_never_removed(tmp_path, capsys):
    """The sweep: 'aohm convert wave.film DIR/out.film' removed a *directory* named
    '.out.film.abcdefgh.tmp' with everything in it."""
    from aohm import DATA_DIR
    from aohm.cli import main

    folder = tmp_path / ".out.film.abcdefgh.tmp"
    folder.mkdir()
    (folder / "precious.txt").write_text("not a temporary")
    link = tmp_path / ".out.film.ijklmnop.tmp"
    link.symlink_to(folder)
    twin = tmp_path / ".out.film.qrstuvwx.tmp"
    twin.write_text("a file with a second name")
    os.link(twin, tmp_path / "the-same-file.txt")  # a hard link: someone's file, not ours
    assert main(["convert", str(DATA_DIR.parent / "films" / "wave.film"), str(tmp_path / "out.film")]) == 0
    assert (folder / "precious.txt").read_text() == "not a temporary"
    assert link.is_symlink() and twin.exists()
    assert stale_temporaries(tmp_path / "out.film") == []


def test_at_most_one_temporary_is_left_per_target_after_kills(tmp_path):
    """Each save removes the stale temporaries first: a run of killed saves leaves one, not one
    per run (they used to pile up until the next successful save)."""
    target = tmp_path / "walk.film"
    write_atomic(target, "the good film")
    for _ in range(3):
        _killed_save(target)
        left = [p for p in tmp_path.iterdir() if p != target]
        assert len(left) == 1 and left[0].name.startswith(temp_prefix(target))
    assert target.read_text() == "the good film"
