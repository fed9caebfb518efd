"""The ``aohm`` command (docs/design.md section 4).

Each subcommand lives in its own module here with ``register(subparsers)``; the module sets
``func`` on its parser, taking the parsed arguments and returning an exit status. Errors the
user can cause (``AohmError``) become one-line messages on stderr with exit status 2, or 3 for
goals that cannot be reached; nothing user-caused prints a traceback.
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import re
import sys
import textwrap
from pathlib import Path
from types import ModuleType

from aohm import __version__
from aohm.cli.examples import epilog
from aohm.cli.heap import keep_freed_memory
from aohm.cli.numbers import no_silent_numbers
from aohm.errors import AohmError

#: Subcommands in the order ``aohm --help`` lists them; each is the module of that name here.
#: A command imports only its own module (a start that reads the arguments of every command
#: would import the whole program first: about 0.5 s instead of numpy and what the command
#: uses); ``aohm --help`` and a misspelt command import them all. Imported directly, not
#: discovered: a broken install fails loudly instead of losing a subcommand.
SUBCOMMANDS = (
    "gui",
    "info",
    "pose",
    "position",
    "apply",
    "walk",
    "interpolate",
    "key",
    "layers",
    "pin",
    "bake",
    "check",
    "com",
    "fly",
    "convert",
    "render",
    "mirror",
    "envelope",
    "reduce",
    "demo",
    "bench",
)


def command_module(name: str) -> ModuleType:
    """The module of subcommand NAME (``aohm.cli.NAME``), imported on first use."""
    return importlib.import_module(f"aohm.cli.{name}")


class _LinesKept(argparse.HelpFormatter):
    """Wraps each line of a description or an example on its own, so an example's lines stay
    lines (argparse's default joins them) and a long description still wraps."""

    def _fill_text(self, text, width, indent):
        out = []
        for line in text.splitlines():
            lead = line[: len(line) - len(line.lstrip())]
            out.append(
                textwrap.fill(line.strip(), width, initial_indent=indent + lead, subsequent_indent=indent + lead)
                if line.strip()
                else ""
            )
        return "\n".join(out)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # '-1e308' and '-.5e3' are numbers too (argparse only knows '-1' and '-1.5'), so
        # '--goal -1e308 0 0' is not taken for an option
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE
        )

    def error(self, message):  # argparse's own exit status 2, with our one-line style
        self.print_usage(sys.stderr)
        print(f"aohm: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The parser of every subcommand, or of subcommand ONLY alone (what one command reads)."""
    parser = _Parser(prog="aohm", description="AOHM — Animation Of Human Motion: a key-frame editor for human figures.")
    parser.add_argument("--version", action="version", version=f"aohm {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)
    for name in SUBCOMMANDS if only is None else (only,):
        command_module(name).register(sub)
    # every subcommand's help opens with its one line and ends with an example (aohm.cli.examples)
    for choice in sub._choices_actions:
        p = sub.choices[choice.dest]
        p.formatter_class = _LinesKept
        if p.description is None and choice.help:
            p.description = choice.help[0].upper() + choice.help[1:] + "."
        p.epilog = p.epilog or epilog(choice.dest)
    return parser


def unknown_option_message(parser: argparse.ArgumentParser, extra: list[str]) -> str:
    """The line for arguments a subcommand does not take: a misspelt option is named with the
    options it may have meant ('--veiw' → '--view')."""
    options = sorted({s for a in parser._actions for s in a.option_strings})
    for word in extra:
        if word.startswith("-") and not parser._negative_number_matcher.match(word):
            name = word.split("=", 1)[0]
            close = difflib.get_close_matches(name, options, n=2, cutoff=0.6)
            hint = f" (did you mean {' or '.join(close)}?)" if close else ""
            return f"unknown option '{name}'{hint}"
    return f"unrecognized arguments: {' '.join(extra)}"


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
    commands = SUBCOMMANDS
    if argv:
        message = unknown_command_message(argv[0], commands)
        if message:
            print(f"aohm: {message}", file=sys.stderr)
            return 2
    # 'aohm' alone, 'aohm FILM' or 'aohm --demo wave' (an option only the editor has) starts the
    # editor (docs/design.md section 4)
    editor_option = argv and argv[0].split("=", 1)[0] in ("--demo", "--screenshot", "--quit-after", "--size")
    if "gui" in commands and (not argv or editor_option or (argv[0] not in commands and not argv[0].startswith("-"))):
        argv = ["gui", *argv]
    parser = build_parser(argv[0] if argv and argv[0] in commands else None)
    args, extra = parser.parse_known_args(argv)
    if extra:  # said with the subcommand's own usage, not the top level's
        named = getattr(args, "command", None)
        where = parser._subparsers._group_actions[0].choices.get(named, parser) if named else parser
        where.error(unknown_option_message(where, extra))
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        if args.command == "gui":  # the editor says its own errors in its window
            return int(args.func(args) or 0)
        with no_silent_numbers():
            return int(args.func(args) or 0)
    except AohmError as e:
        print(f"aohm: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
