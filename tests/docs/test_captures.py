"""docs/captures.md runs as written, in an empty folder: each ``sh`` block's commands, the first
of which copies the capture that ships with the program, and the output the page shows under a
block is what those commands print (line by line, in order). CI runs the same blocks with the
wheel's ``aohm`` (.ci/run)."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "captures.md"


def blocks(text: str) -> list[tuple[list[str], list[str]]]:
    """(commands, the output shown after them) for every ```sh block of the page: the output
    is the indented block that follows it, blank lines between allowed."""
    lines = text.splitlines()
    out, i = [], 0
    while i < len(lines):
        if lines[i].strip() != "```sh":
            i += 1
            continue
        end = lines.index("```", i + 1)
        commands = [c for c in lines[i + 1 : end] if c.strip()]
        i = end + 1
        while i < len(lines) and not lines[i].strip():
            i += 1
        shown = []
        while i < len(lines) and (lines[i].startswith("    ") or not lines[i].strip()):
            if lines[i].strip():
                shown.append(lines[i][4:])
            i += 1
        out.append((commands, shown))
    return out


def test_the_page_has_its_blocks_and_shows_their_output():
    found = blocks(PAGE.read_text(encoding="utf-8"))
    assert len(found) == 7
    assert found[0][0] == ["aohm demo capture -o capture.bvh"]  # from nothing but the program
    assert all(shown for _, shown in found)
    assert "docs/captures.md" in (ROOT / "README.md").read_text(encoding="utf-8")


def test_every_command_runs_and_prints_what_the_page_shows(tmp_path):
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    aohm = bin_dir / "aohm"  # the command as installed, run by this interpreter
    aohm.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m aohm "$@"\n')
    aohm.chmod(aohm.stat().st_mode | stat.S_IEXEC)
    work = tmp_path / "work"
    work.mkdir()
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}", "XDG_CONFIG_HOME": str(tmp_path)}
    for commands, shown in blocks(PAGE.read_text(encoding="utf-8")):
        printed = []
        for command in commands:
            run = subprocess.run(["sh", "-c", command], cwd=work, env=env, capture_output=True, text=True)
            assert run.returncode == 0, (command, run.stderr)
            printed += run.stdout.splitlines()
        at = 0
        for line in shown:  # each shown line, in order, among what was printed
            assert line in printed[at:], (commands, line, printed)
            at = printed.index(line, at) + 1
    assert (work / "raised.png").stat().st_size > 0 and (work / "mirrored.film").exists()
