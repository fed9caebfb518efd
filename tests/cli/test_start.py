"""A command starts without what it does not use: ``aohm info``, ``pose``, ``check`` and ``apply``
import no Qt, no OpenGL, no window, drawing or benchmark code (they are imported where they are
needed, so a script calling the command does not pay for them)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("PySide6", "shiboken6", "moderngl", "OpenGL", "aohm.ui", "aohm.render", "aohm.bench")

CHILD = """
import json, sys
from aohm.cli import main
code = main(sys.argv[1:])
print(json.dumps({"code": code, "modules": sorted(sys.modules)}))
"""


@pytest.mark.parametrize("args", [["info"], ["pose"], ["check"], ["apply", "--list"]], ids=" ".join)
def test_the_light_commands_import_nothing_heavy(tmp_path, args):
    r = subprocess.run([sys.executable, "-c", CHILD, *args], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout.strip().splitlines()[-1])
    assert report["code"] == 0
    heavy = [m for m in report["modules"] if any(m == h or m.startswith(h + ".") for h in HEAVY)]
    assert heavy == []


def test_the_lists_written_out_for_the_parser_are_the_real_ones():
    from aohm.bench import TOPICS
    from aohm.cli import bench, render
    from aohm.render.views import LAYOUTS

    assert render.LAYOUTS == LAYOUTS and bench.TOPICS == TOPICS


@pytest.mark.parametrize("args", [["info"], ["info", "--json"]], ids=" ".join)
def test_info_reads_the_figure_without_the_other_commands_or_the_inbetweener(tmp_path, args):
    # the start of `aohm info` is numpy and the figure reader (aohm bench start times it): a
    # command imports its own module only, and a figure has no inbetweens to check
    r = subprocess.run([sys.executable, "-c", CHILD, *args], capture_output=True, text=True, cwd=tmp_path)
    report = json.loads(r.stdout.strip().splitlines()[-1])
    assert report["code"] == 0
    loaded = [
        m
        for m in report["modules"]
        if m.startswith(
            ("aohm.interp", "aohm.motion", "aohm.kinematics", "aohm.editor", "aohm.cli.apply", "aohm.cli.gui")
        )
    ]
    assert loaded == []


def test_every_subcommand_module_is_listed_by_name():
    # the parser imports the subcommands by the names in SUBCOMMANDS: a module with register()
    # that is not listed would never be reachable
    import ast
    from pathlib import Path

    from aohm.cli import SUBCOMMANDS

    folder = Path(__file__).resolve().parents[2] / "aohm" / "cli"
    with_register = sorted(
        p.stem
        for p in folder.glob("*.py")
        if any(
            isinstance(n, ast.FunctionDef) and n.name == "register"
            for n in ast.parse(p.read_text(encoding="utf-8")).body
        )
    )
    assert with_register == sorted(SUBCOMMANDS)
