"""The menu-command library: system commands (data/m-com.file) and the animator's own.

System commands carry the thesis's ``sys-flg`` (section 4.1.4): they cannot be deleted or
overwritten. User commands live in a separate file (by default
``~/.config/aohm/user-m-com.file``, or under ``$XDG_CONFIG_HOME``), so installing a new version
of the program, which replaces data/m-com.file, never loses them.

Loading reports each broken command as a :class:`FormatError` and skips it; a command that
calls an unknown or broken command, or calls itself directly or through others, is broken too,
and so is one that would run more than MAX_MENU_OPERATIONS primitive operations with its calls
expanded, or nest calls more than MAX_CALL_DEPTH deep (aohm.policy).
"""

from __future__ import annotations

import os
from pathlib import Path

from aohm import DATA_DIR
from aohm.errors import AohmError, FormatError
from aohm.io.atomic import SaveError
from aohm.policy import MAX_MENU_OPERATIONS, NO_SUCH_FILE
from aohm.io.figure import default_skeleton
from aohm.io.mcom import CommandText, OperationText, UnknownCommandJoint, valid_name
from aohm.io.registry import read, write
from aohm.motion.command import MAX_CALL_DEPTH, MenuCommand, UnknownCommand
from aohm.motion.operations import Call, Positioning, Rotation, Support, Translation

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
        problem = budget_problem(name, expansion(trial))
        if problem:
            raise CommandRefused(problem)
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
        write(
            users, path, "menu-commands", comment="The animator's own menu commands (AOHM DEFINE-COM); docs/formats.md"
        )
        return path


def _cycle_through(start: str, commands: dict) -> list[str] | None:
    """A shortest call path start → ... → start, if there is one (breadth first, each command
    visited once)."""
    came_from: dict[str, str] = {}
    frontier = [start]
    while frontier:
        nxt = []
        for name in frontier:
            for callee in commands[name].calls if name in commands else ():
                if callee == start:
                    path = [name]
                    while path[-1] != start:
                        path.append(came_from[path[-1]])
                    return [start, *reversed(path[:-1]), start] if name != start else [start, start]
                if callee not in came_from and callee in commands:
                    came_from[callee] = name
                    nxt.append(callee)
        frontier = nxt
    return None


def expansion(commands: dict) -> dict[str, tuple[int, int]]:
    """{name: (primitive operations it runs with every call expanded, call depth)} for commands
    that call no cycle (each command worked out once, so a 'call bomb' costs nothing here).
    Counts stop growing past MAX_MENU_OPERATIONS + 1, depths past MAX_CALL_DEPTH + 1."""
    out: dict[str, tuple[int, int]] = {}
    cap_ops, cap_depth = MAX_MENU_OPERATIONS + 1, MAX_CALL_DEPTH + 1
    for top in commands:
        if top in out:
            continue
        stack = [(top, False)]
        busy: set[str] = set()  # on the current call path: a cycle is not followed round again
        while stack:
            name, ready = stack.pop()
            if name in out:
                continue
            callees = [c for c in commands[name].calls if c in commands]
            if not ready:
                busy.add(name)
                stack.append((name, True))
                stack.extend((c, False) for c in callees if c not in out and c not in busy)
                continue
            busy.discard(name)
            ops, depth = 0, 1
            for op in commands[name].operations:
                callee = getattr(op, "command", None)
                if callee is None:
                    ops += 1
                elif callee.upper() in out:
                    sub_ops, sub_depth = out[callee.upper()]
                    ops += sub_ops
                    depth = max(depth, sub_depth + 1)
            out[name] = (min(ops, cap_ops), min(depth, cap_depth))
    return out


def call_budget_problem(command: MenuCommand, library: "Library") -> str | None:
    """Why running ``command`` with ``library`` would go beyond the budgets, or None."""
    commands = dict(library._commands)
    commands[command.name] = command
    if _cycle_through(command.name, commands):
        return None  # a cycle is refused when the run meets it, naming the call path
    return budget_problem(command.name, expansion(commands))


def budget_problem(name: str, counts: dict) -> str | None:
    """Why command ``name`` is beyond the menu-command budgets, or None."""
    ops, depth = counts[name]
    if depth > MAX_CALL_DEPTH:
        return f"command {name} nests calls more than {MAX_CALL_DEPTH} deep (the limit)"
    if ops > MAX_MENU_OPERATIONS:
        return (
            f"command {name} would run more than {MAX_MENU_OPERATIONS} primitive operations with its "
            f"calls expanded (the limit)"
        )
    return None


def _read(path, system: bool, skeleton):
    """The commands of one m-com file (aohm.io.mcom reads the text) and the errors of the skipped ones."""
    got = read(path, "menu-commands", joints=tuple(skeleton.names), points=skeleton.effector_names)
    return [command_of(c, system) for c in got.value], list(got.notes)


def command_of(text: CommandText, system: bool) -> MenuCommand:
    """The menu command an m-com file's 'command … end' block describes."""
    return MenuCommand(
        text.name,
        system,
        [operation_of(o) for o in text.operations],
        line=text.line,
        op_lines=list(text.op_lines),
        description=text.description,
    )


def operation_of(op: OperationText):
    """The primitive operation of one line of an m-com file."""
    if op.kind == "call":
        assert op.command is not None  # the reader gives a call its command, a rotation its joint and axis
        return Call(op.command)
    if op.kind == "support":
        return Support(op.joints)
    if op.kind == "translate":
        x, y, z = op.values
        return Translation(x, y, z, relative=op.relative)
    assert op.joint is not None
    if op.kind == "position":
        x, y, z = op.values
        return Positioning(op.joint, x, y, z, relative=op.relative)
    assert op.axis is not None
    return Rotation(op.joint, op.axis, op.values[0], relative=op.relative)


#: joints a summary of skipped commands names before it says "…"
NAMED_JOINTS = 6
#: from this many commands of one file skipped for unknown joints, one line says them all
SUMMED_FROM = 3


def skipped_messages(errors) -> list[str]:
    """The errors of :func:`load_library` as the animator reads them, a broken command marked
    as skipped. Many commands of one file skipped for naming joints the figure lacks (every
    system command, on a capture's figure) are said in one line, with the joints they name;
    one or two (a typo) each with its file and line."""
    lacking: dict[str, list] = {}
    for e in errors:
        if isinstance(e, UnknownCommandJoint):
            lacking.setdefault(e.path, []).append(e)
    lines = []
    for path, skipped in lacking.items():
        if len(skipped) < SUMMED_FROM:
            continue
        names = list(dict.fromkeys(e.joint for e in skipped))
        shown = ", ".join(names[:NAMED_JOINTS]) + (", …" if len(names) > NAMED_JOINTS else "")
        lines.append(f"{path}: {len(skipped)} commands skipped: they name joints this figure does not have ({shown})")
    for e in errors:
        if isinstance(e, UnknownCommandJoint) and len(lacking[e.path]) >= SUMMED_FROM:
            continue
        lines.append(str(e) + (" (command skipped)" if getattr(e, "line", None) is not None else ""))
    return lines


def why_skipped(errors, name: str) -> str | None:
    """Why the command called ``name`` is not in the library, when reading its file skipped it
    (one of ``errors``); None when no file defined it. Asked for by name, a skipped command is
    not an unknown one: the animator wrote it, and the message says what is wrong with it."""
    for e in errors:
        if getattr(e, "command", None) == str(name).upper():
            if isinstance(e, UnknownCommandJoint):
                where = f"{e.path}:{e.line}" if e.line is not None else e.path
                return f"{where}: it names the joint {e.joint!r}, which this figure does not have"
            return str(e)
    return None


def load_library(system_path=SYSTEM_FILE, user_path=None, skeleton=None) -> tuple[Library, list[FormatError]]:
    """The library and the errors of the commands that were skipped.

    ``user_path`` None means the default user file if it exists; False means none. A user
    file that is named but does not exist is reported among the errors (the library still
    saves new user commands there). Joint names are checked against ``skeleton`` (the default
    figure when None).
    """
    if skeleton is None:
        skeleton = default_skeleton()
    if system_path:
        system, errors = _read(system_path, True, skeleton)
    else:
        system, errors = [], []
    sources = {c.name: (system_path, c) for c in system}
    upath = default_user_path() if user_path is None else (Path(user_path) if user_path else None)
    if upath is not None and (user_path or upath.exists()):
        if not upath.exists():
            errors.append(FormatError(upath, None, f"{NO_SUCH_FILE}; no user commands read from it"))
        else:
            users, uerr = _read(upath, False, skeleton)
            errors += uerr
            for c in users:
                if c.name in sources and sources[c.name][1].system:
                    errors.append(
                        FormatError(upath, c.line, f"{c.name} is a system command; a user command cannot replace it")
                    )
                    continue
                sources[c.name] = (upath, c)
    errors += _drop_broken_calls(sources)
    lib = Library([c for _, c in sources.values()], upath or None)
    return lib, errors


def _drop_broken_calls(sources: dict) -> list[FormatError]:
    """Remove commands that call unknown commands or themselves, or that would run more than the
    budgets allow; one error for each. Linear in the commands and their calls."""
    errors = []
    cmds = {n: c for n, (_, c) in sources.items()}
    # cycles first: every command on a call cycle is reported at its own 'command' line
    cyclic: dict[str, list[str]] = {}
    for name in _on_cycles(cmds):
        if name in cyclic:
            continue
        cyc = _cycle_through(name, cmds)
        if cyc is None:
            continue
        ring = cyc[:-1]
        for k, member in enumerate(ring):  # every command on this ring shares its cycle
            if member not in cyclic:
                cyclic[member] = [*ring[k:], *ring[:k], member]
    for name in [n for n in sources if n in cyclic]:
        cyc = cyclic[name]
        path, c = sources.pop(name)
        how = "itself" if len(cyc) == 2 else f"itself through {_names(cyc[1:-1])}"
        errors.append(FormatError(path, c.line, f"command {name} calls {how} ({_names(cyc)})"))
    # then anything that calls something missing, and whatever calls that, through reverse calls
    callers: dict[str, list[str]] = {}
    for name, (_, c) in sources.items():
        for callee in c.calls:
            callers.setdefault(callee, []).append(name)
    queue = [name for name, (_, c) in sources.items() if any(callee not in sources for callee in c.calls)]
    while queue:
        name = queue.pop()
        if name not in sources:
            continue
        path, c = sources[name]
        callee = next((x for x in c.calls if x not in sources), None)
        if callee is None:
            continue
        line = [ln for op, ln in zip(c.operations, c.op_lines) if getattr(op, "command", "").upper() == callee]
        why = "which is broken" if callee in cyclic else "which is not defined"
        errors.append(FormatError(path, line[0] if line else c.line, f"command {name} calls {callee}, {why}"))
        del sources[name]
        queue.extend(callers.get(name, ()))
    # and last the budgets: calls expanded, no command may run more than the limits allow
    counts = expansion({n: c for n, (_, c) in sources.items()})
    for name in list(sources):
        problem = budget_problem(name, counts)
        if problem:
            path, c = sources.pop(name)
            errors.append(FormatError(path, c.line, problem))
    return errors


def _names(path: list[str], most: int = 12) -> str:
    """A call path for a message; a long one shortened in the middle."""
    if len(path) <= most:
        return " → ".join(path)
    return " → ".join(path[: most // 2]) + f" → … ({len(path) - most} more) → " + " → ".join(path[-most // 2 :])


def _on_cycles(commands: dict) -> list[str]:
    """Commands on a call cycle (Tarjan's strongly connected components, iteratively), in
    definition order."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: set[str] = set()
    counter = 0
    for root in commands:
        if root in index:
            continue
        work = [(root, iter(commands[root].calls))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            name, callees = work[-1]
            advanced = False
            for callee in callees:
                if callee not in commands:
                    continue
                if callee not in index:
                    index[callee] = low[callee] = counter
                    counter += 1
                    stack.append(callee)
                    on_stack.add(callee)
                    work.append((callee, iter(commands[callee].calls)))
                    advanced = True
                    break
                if callee in on_stack:
                    low[name] = min(low[name], index[callee])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[name])
            if low[name] == index[name]:
                group = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    group.append(member)
                    if member == name:
                        break
                if len(group) > 1 or name in commands[name].calls:
                    found.update(group)
    return [n for n in commands if n in found]
