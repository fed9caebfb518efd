"""The repository stands on its own: no code, test or doc points at a folder outside it or at a
list of issues a clone does not have. A comment says why, or cites the thesis section or a
section of docs/design.md; the measures are defined in docs/measures.md, the captures' origins
in tests/data/bvh/NOTICE.md."""

from __future__ import annotations

import os
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Each pattern is written so that this file does not match it.
OUTSIDE = [
    re.compile(r"\.\./" + "shared"),  # the folder beside the checkout
    re.compile(r"\b(?:DESIGN|MEASURED|SOURCES)" + r"\.md"),  # the design notes that lived there
    re.compile(r"\b[Ii]ssues? #?\d+"),  # an issue by number
    re.compile(r"\b[Ii]ssue" + r' "'),  # an issue by title
]

TEXT = {".py", ".md", ".toml", ".sh", ".txt", ".cfg", ".ini", ".yaml", ".yml", ""}
NOT_OURS = {
    ".git",
    "__pycache__",
    "build",
    "dist",
    ".venv",
    "venv",
    ".hypothesis",
    ".pytest_cache",
    ".ruff_cache",
    ".mypy_cache",
    "out",
}


def project_files():
    # os.walk, so that a virtual environment or .git is pruned, not walked and then skipped
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(d for d in dirs if d not in NOT_OURS and not d.endswith(".egg-info"))
        for name in sorted(files):
            path = Path(folder) / name
            if path.suffix in TEXT and path.is_file():
                yield path.relative_to(ROOT).as_posix(), path


def references(text: str) -> list[tuple[int, str]]:
    return [(n, line.strip()) for n, line in enumerate(text.splitlines(), 1) if any(p.search(line) for p in OUTSIDE)]


def test_the_patterns_find_what_they_are_for():
    # an independent check that the search is not vacuous
    assert references("see ../" + "shared/DESIGN" + ".md")
    assert references("(is" + "sue 12, item 3)") and references("Is" + "sue 13: stale")
    assert references("(is" + 'sue "Live animation")')
    assert not references("the tissue 3 cm") and not references("docs/design.md section 3")


def test_nothing_refers_outside_the_repository():
    found = {}
    seen = 0
    for rel, path in project_files():
        seen += 1
        hits = references(path.read_text(encoding="utf-8", errors="replace"))
        if hits:
            found[rel] = hits
    assert seen > 100, "the walk over the repository found almost nothing"
    assert not found, "\n".join(f"{rel}:{n}: {line}" for rel, hits in found.items() for n, line in hits)
