"""The ``aohm`` command (DESIGN.md section 4).

Each subcommand lives in its own module here with ``register(subparsers)``; the module sets
``func`` on its parser, taking the parsed arguments and returning an exit status. Errors the
user can cause (``AohmError``) become one-line messages on stderr with exit status 2, or 3 for
goals that cannot be reached; nothing user-caused prints a traceback.
"""

from __future__ import annotations

import argparse
import difflib
import re
import sys
from pathlib import Path

from aohm import __version__
from aohm.cli import apply, bench, check, convert, gui, info, interpolate, pose, position, render, walk
from aohm.cli import envelope, mirror  # issue 15
from aohm.cli import reduce  # issue 12
from aohm.cli import bake, key
from aohm.cli import layers  # issue 22
from aohm.cli.heap import keep_freed_memory
from aohm.errors import AohmError

#: Subcommand modules in the order ``aohm --help`` lists them (imported directly: a broken
#: install fails loudly instead of losing a subcommand).
MODULES = (gui, info, pose, position, apply, walk, interpolate, key, layers, bake, check, convert, render, mirror, envelope, reduce, bench)
SUBCOMMANDS = tuple(m.__name__.rsplit(".", 1)[1] for m in MODULES)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # '-1e308' and '-.5e3' are numbers too (argparse only knows '-1' and '-1.5'), so
        # '--goal -1e308 0 0' is not taken for an option (issue 13)
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)

    def error(self, message):  # argparse's own exit status 2, with our one-line style
        self.print_usage(sys.stderr)
        print(f"aohm: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="aohm", description="AOHM — Animation Of Human Motion: a key-frame editor for human figures.")
    parser.add_argument("--version", action="version", version=f"aohm {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)
    for module in MODULES:
        module.register(sub)
    return parser


def _looks_like_a_file(word: str) -> bool:
    """'films/wave.film', 'x.bvh' or an existing path is meant as a file; a bare word is not."""
    return Path(word).exists() or "/" in word or "\\" in word or Path(word).suffix != ""


def unknown_command_message(word: str, commands) -> str | None:
    """The one line for ``aohm WORD ...`` when WORD is neither a subcommand nor a file, else None."""
    if word in commands or word.startswith("-") or _looks_like_a_file(word):
        return None
    close = difflib.get_close_matches(word.lower(), sorted(commands), n=3, cutoff=0.6)
    if close:
        return f"unknown command '{word}' (did you mean {' or '.join(close)}?)"
    return f"unknown command '{word}' (the commands are {', '.join(commands)})"


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    keep_freed_memory()
    parser = build_parser()
    commands = SUBCOMMANDS
    if argv:
        message = unknown_command_message(argv[0], commands)
        if message:
            print(f"aohm: {message}", file=sys.stderr)
            return 2
    # 'aohm' alone, 'aohm FILM' or 'aohm --demo wave' (an option only the editor has) starts the
    # editor (DESIGN.md section 4)
    editor_option = argv and argv[0].split("=", 1)[0] in ("--demo", "--screenshot", "--quit-after", "--size")
    if "gui" in commands and (not argv or editor_option
                              or (argv[0] not in commands and not argv[0].startswith("-"))):
        argv = ["gui", *argv]
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except AohmError as e:
        print(f"aohm: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
