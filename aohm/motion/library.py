"""The menu-command library: system commands (data/m-com.file) and the animator's own.

System commands carry the thesis's ``sys-flg`` (section 4.1.4): they cannot be deleted or
overwritten. User commands live in a separate file (by default
``~/.config/aohm/user-m-com.file``, or under ``$XDG_CONFIG_HOME``), so installing a new version
of the program, which replaces data/m-com.file, never loses them.

Loading reports each broken command as a :class:`FormatError` and skips it; a command that
calls an unknown or broken command, or calls itself directly or through others, is broken too.
"""

from __future__ import annotations

import os
from pathlib import Path

from aohm import DATA_DIR
from aohm.errors import AohmError, FormatError
from aohm.io.atomic import SaveError, write_atomic
from aohm.io.text import read_text
from aohm.motion.command import MenuCommand, UnknownCommand
from aohm.motion.mcom import mcom_text, parse_mcom, valid_name

SYSTEM_FILE = DATA_DIR / "m-com.file"


class CommandRefused(AohmError):
    """A library change that is not allowed (deleting or overwriting a system command, ...)."""


def default_user_path() -> Path:
    base = os.environ.get("XDG_CONFIG_HOME") or Path.home() / ".config"
    return Path(base) / "aohm" / "user-m-com.file"


class Library:
    def __init__(self, commands=(), user_path=None):
        self._commands: dict[str, MenuCommand] = {}
        for c in commands:
            self._commands[c.name] = c
        self.user_path = Path(user_path) if user_path else default_user_path()

    # --- lookup -------------------------------------------------------------------------------
    def names(self) -> list[str]:
        """System commands first (in file order), then the animator's."""
        return self.system_names() + self.user_names()

    def system_names(self) -> list[str]:
        return [n for n, c in self._commands.items() if c.system]

    def user_names(self) -> list[str]:
        return [n for n, c in self._commands.items() if not c.system]

    def __contains__(self, name) -> bool:
        return str(name).upper() in self._commands

    def __len__(self) -> int:
        return len(self._commands)

    def get(self, name: str) -> MenuCommand:
        try:
            return self._commands[str(name).upper()]
        except KeyError:
            raise UnknownCommand(str(name), self.names()) from None

    # --- DEFINE-COM / DEL-COM -----------------------------------------------------------------
    def add_user(self, command: MenuCommand) -> MenuCommand:
        """Add (or replace) an animator's command; system names and broken calls are refused."""
        name = command.name.upper()
        if not valid_name(name):
            raise CommandRefused(f"{command.name!r} is not a command name: use letters, digits and - _ . +")
        old = self._commands.get(name)
        if old is not None and old.system:
            raise CommandRefused(f"{name} is a system command and cannot be overwritten; choose another name")
        cmd = command.copy(name=name, system=False)
        for callee in cmd.calls:
            if callee not in self._commands and callee != name:
                raise CommandRefused(f"{name} calls {callee}, which is not in the library")
        trial = dict(self._commands)
        trial[name] = cmd
        cycle = _cycle_through(name, trial)
        if cycle:
            raise CommandRefused(f"{name} would call itself ({' → '.join(cycle)})")
        self._commands[name] = cmd
        return cmd

    def delete(self, name: str) -> None:
        cmd = self.get(name)
        if cmd.system:
            raise CommandRefused(f"{cmd.name} is a system command and cannot be deleted")
        users = [c.name for c in self._commands.values() if cmd.name in c.calls and c.name != cmd.name]
        if users:
            raise CommandRefused(f"{cmd.name} is called by {', '.join(users)}; delete or change those first")
        del self._commands[cmd.name]

    def save_user(self, path=None) -> Path:
        """Write the animator's commands (atomically: a failed save keeps the old file)."""
        path = Path(path) if path else self.user_path
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise SaveError(f"{path}: cannot make the folder {path.parent}: {e.strerror or e}") from None
        users = [self._commands[n] for n in self.user_names()]
        write_atomic(path, mcom_text(users, "The animator's own menu commands (AOHM DEFINE-COM); "
                                            "docs/formats.md"))
        return path


def _cycle_through(start: str, commands: dict) -> list[str] | None:
    """A call path start → ... → start, if there is one."""
    stack = [(start, [start])]
    seen = set()
    while stack:
        name, path = stack.pop()
        for callee in commands[name].calls if name in commands else ():
            if callee == start:
                return [*path, callee]
            if callee not in seen:
                seen.add(callee)
                stack.append((callee, [*path, callee]))
    return None


def _read(path, system: bool, skeleton):
    try:
        text = read_text(path)
    except FormatError as e:
        return [], [e]
    return parse_mcom(text, path, system=system, joints=tuple(skeleton.names), points=skeleton.effector_names)


def load_library(system_path=SYSTEM_FILE, user_path=None, skeleton=None) -> tuple[Library, list[FormatError]]:
    """The library and the errors of the commands that were skipped.

    ``user_path`` None means the default user file if it exists; False means none. A user
    file that is named but does not exist is reported among the errors (the library still
    saves new user commands there). Joint names are checked against ``skeleton`` (the default
    figure when None).
    """
    if skeleton is None:
        from aohm.io.figure import default_skeleton

        skeleton = default_skeleton()
    system, errors = _read(system_path, True, skeleton) if system_path else ([], [])
    sources = {c.name: (system_path, c) for c in system}
    upath = default_user_path() if user_path is None else (Path(user_path) if user_path else None)
    if upath is not None and (user_path or upath.exists()):
        if not upath.exists():
            errors.append(FormatError(upath, None, "no such file; no user commands read from it"))
        else:
            users, uerr = _read(upath, False, skeleton)
            errors += uerr
            for c in users:
                if c.name in sources and sources[c.name][1].system:
                    errors.append(FormatError(upath, c.line, f"{c.name} is a system command; "
                                                             "a user command cannot replace it"))
                    continue
                sources[c.name] = (upath, c)
    errors += _drop_broken_calls(sources)
    lib = Library([c for _, c in sources.values()], upath or None)
    return lib, errors


def _drop_broken_calls(sources: dict) -> list[FormatError]:
    """Remove commands that call unknown commands or themselves; one error for each."""
    errors = []
    # cycles first: every command on a call cycle is reported at its own 'command' line
    cyclic = {}
    for name in list(sources):
        cmds = {n: c for n, (_, c) in sources.items()}
        cyc = _cycle_through(name, cmds)
        if cyc:
            cyclic[name] = cyc
    for name, cyc in cyclic.items():
        path, c = sources.pop(name)
        how = "itself" if len(cyc) == 2 else f"itself through {' → '.join(cyc[1:-1])}"
        errors.append(FormatError(path, c.line, f"command {name} calls {how} ({' → '.join(cyc)})"))
    changed = True
    while changed:  # then anything that calls something missing, until nothing changes
        changed = False
        for name in list(sources):
            path, c = sources[name]
            for k, callee in enumerate(c.calls):
                if callee not in sources:
                    line = [ln for op, ln in zip(c.operations, c.op_lines) if getattr(op, "command", None) == callee]
                    why = "which is broken" if callee in cyclic else "which is not defined"
                    errors.append(FormatError(path, line[0] if line else c.line,
                                              f"command {name} calls {callee}, {why}"))
                    del sources[name]
                    changed = True
                    break
    return errors
