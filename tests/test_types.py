"""The core type-checks: mypy, configured in pyproject.toml ([tool.mypy]), finds no error in the
model, kinematics, inbetweener, formats, editor and motion rooms. Run here so the README's test
command (and so CI) keeps it clean; nothing in those rooms silences it wholesale."""

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIG = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["mypy"]
CORE = ("aohm/model", "aohm/kinematics", "aohm/interp", "aohm/io", "aohm/editor")


def test_mypy_finds_no_error_in_the_core():
    pytest.importorskip("mypy", reason="mypy is not installed (sh scripts/install.sh --test installs it)")
    r = subprocess.run(
        [sys.executable, "-m", "mypy", "--no-error-summary", "--hide-error-context"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    errors = [line for line in r.stdout.splitlines() if ": error:" in line]
    assert r.returncode == 0 and not errors, r.stdout + r.stderr


def test_the_check_covers_every_core_room_and_hides_none():
    assert set(CORE) <= set(CONFIG["files"])
    assert all((ROOT / f).is_dir() for f in CONFIG["files"])
    assert not CONFIG.get("ignore_errors")
    for override in CONFIG.get("overrides", []):
        # only third-party modules without type information may be let off, never our own
        assert not override.get("ignore_errors")
        modules = override["module"] if isinstance(override["module"], list) else [override["module"]]
        assert not any(m.startswith("aohm") for m in modules), modules


def test_no_line_of_the_checked_rooms_silences_the_checker():
    silenced = [
        f"{p.relative_to(ROOT)}:{i}"
        for f in CONFIG["files"]
        for p in sorted((ROOT / f).rglob("*.py"))
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if re.search(r"#\s*type:\s*ignore|#\s*mypy:", line)
    ]
    assert silenced == []
