"""The README's first film runs as written in an empty folder, and what the text after it quotes
("gap 1: left foot held", ...) is what the commands print."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def first_film() -> tuple[list[str], list[str]]:
    """(the commands of the block, the phrases the paragraph after it quotes)."""
    part = README.split("A first film from the command line", 1)[1]
    lines = part.splitlines()[1:]
    commands = []
    i = 0
    while i < len(lines) and (not lines[i].strip() or lines[i].startswith("    ")):
        if lines[i].strip():
            commands.append(lines[i].strip())
        i += 1
    paragraph = " ".join(lines[i:]).split("\n\n", 1)[0]
    paragraph = paragraph.split("## ", 1)[0]
    return commands, re.findall(r'"([^"]+)"', paragraph)


def test_the_first_film_runs_in_an_empty_folder_and_prints_what_the_readme_quotes(tmp_path):
    commands, quoted = first_film()
    assert len(commands) == 5 and all(c.startswith("aohm ") for c in commands)
    assert len(quoted) >= 3
    printed = []
    for command in commands:
        r = subprocess.run(
            [sys.executable, "-m", "aohm", *shlex.split(command)[1:]],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert r.returncode == 0, (command, r.stderr)
        printed += [line.strip() for line in r.stdout.splitlines()]
    for phrase in quoted:
        assert phrase in printed, (phrase, printed)
    assert (tmp_path / "steps.gif").stat().st_size > 0
