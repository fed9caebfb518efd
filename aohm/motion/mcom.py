"""The m-com file: menu commands as human-editable text (docs/formats.md).

    AOHM-MENU-COMMANDS 1
    command STEP-RIGHT
        rotate RHIP theta to 30.1      # absolute: set θ
        rotate RKNEE theta by 60       # relative: add to θ
        translate by 0 -5 0            # move the whole body
        position RWRIST to -20 120 45  # reach solver; 'by' = from where the joint is now
        position RWRIST.end by 0 10 0  # an end-effector (hand, foot, head end) may be positioned too
        call HANDS-ON-HIPS             # another menu command
    end

Every broken command becomes one :class:`FormatError` (file and line) and is skipped; the rest
of the file still loads. Calls are checked by the library once all files are read, because a
user command may call a system command defined in another file.
"""

from __future__ import annotations

import re

from aohm.errors import FormatError
from aohm.io.budgets import MAX_MENU_COMMANDS
from aohm.io.text import fmt_number, number
from aohm.motion.command import MenuCommand
from aohm.motion.operations import AXIS_NAMES, AXIS_WORDS, Call, ParameterError, Positioning, Rotation, Translation

MAGIC = "AOHM-MENU-COMMANDS"
VERSION = 1
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")
OPERATIONS = ("rotate", "translate", "position", "call")


def valid_name(name: str) -> bool:
    return bool(NAME_RE.match(name)) and name.lower() not in ("end", "command")


def parse_mcom(text: str, path="m-com.file", *, system: bool, joints=None, points=None) -> tuple[list[MenuCommand], list[FormatError]]:
    """Commands of one file and the errors of the broken ones (each skipped)."""
    commands: list[MenuCommand] = []
    errors: list[FormatError] = []
    seen: set[str] = set()
    lines = [(n, raw.split("#", 1)[0].split()) for n, raw in enumerate(text.splitlines(), start=1)]
    lines = [(n, w) for n, w in lines if w]
    if not lines or lines[0][1][0] != MAGIC:
        return [], [FormatError(path, lines[0][0] if lines else 1,
                                f"not a menu-command file: the first line must be '{MAGIC} {VERSION}'")]
    n0, head = lines[0]
    if len(head) != 2 or head[1] != str(VERSION):
        return [], [FormatError(path, n0, f"unsupported menu-command file version {' '.join(head[1:]) or '(none)'}; "
                                          f"this program reads version {VERSION}")]
    current: MenuCommand | None = None
    broken: FormatError | None = None

    def close(line_no: int | None):
        nonlocal current, broken
        if current is not None:
            if broken is None and not current.operations:
                broken = FormatError(path, current.line, f"command {current.name} has no operations")
            if broken is not None:
                errors.append(broken)
            elif current.name in seen:
                errors.append(FormatError(path, current.line, f"command {current.name} is defined twice in this file"))
            else:
                seen.add(current.name)
                commands.append(current)
        current, broken = None, None

    for n, words in lines[1:]:
        key = words[0].lower()
        if key == "command":
            if len(commands) + len(errors) >= MAX_MENU_COMMANDS:
                errors.append(FormatError(path, n, f"more than {MAX_MENU_COMMANDS} commands in one file (the "
                                                   "limit); the rest of the file is not read"))
                current = None
                break
            if current is not None:
                broken = broken or FormatError(path, current.line, f"command {current.name} has no 'end' line")
                close(n)
            if len(words) != 2 or not valid_name(words[1]):
                current = MenuCommand("?", system, [], line=n)
                broken = FormatError(path, n, "expected 'command NAME' (letters, digits, - _ . +)")
                continue
            current = MenuCommand(words[1], system, [], line=n)
            continue
        if key == "end":
            if current is None:
                errors.append(FormatError(path, n, "'end' without a 'command' line"))
            else:
                if len(words) != 1:
                    broken = broken or FormatError(path, n, "'end' takes nothing after it")
                close(n)
            continue
        if current is None:
            errors.append(FormatError(path, n, f"{words[0]!r} outside a command; expected 'command NAME'"))
            continue
        if broken is not None:
            continue  # the command is already broken: skip to its 'end'
        try:
            current.operations.append(parse_operation(words, path, n, joints, points))
            current.op_lines.append(n)
        except FormatError as e:
            broken = e
    if current is not None:
        broken = broken or FormatError(path, current.line, f"command {current.name} has no 'end' line")
        close(None)
    return commands, errors


def parse_operation(words, path, n, joints=None, points=None):
    key = words[0].lower()
    if key not in OPERATIONS:
        raise FormatError(path, n, f"unknown operation {words[0]!r}; expected one of {', '.join(OPERATIONS)}")
    if key == "call":
        if len(words) != 2:
            raise FormatError(path, n, "expected 'call COMMAND'")
        return Call(words[1].upper())
    if key == "translate":
        mode, vals = _mode(words[1:], 3, "translate by|to X Y Z", path, n)
        return Translation(*vals, relative=mode)
    if len(words) < 2:
        raise FormatError(path, n, f"{key}: the joint name is missing")
    joint = words[1]
    known = joints if joints is None or key != "position" else tuple(joints) + tuple(points or ())
    if known is not None and joint not in known:
        raise FormatError(path, n, f"unknown joint {joint!r} (the figure has {', '.join(joints)})")
    if key == "position":
        mode, vals = _mode(words[2:], 3, f"position {joint} by|to X Y Z", path, n)
        return Positioning(joint, *vals, relative=mode)
    if len(words) < 3 or words[2].lower() not in AXIS_WORDS:
        found = words[2] if len(words) > 2 else "nothing"
        raise FormatError(path, n, f"rotate {joint}: expected the axis theta, phi or psi (or 1, 2, 3), found {found!r}")
    axis = AXIS_WORDS[words[2].lower()]
    mode, vals = _mode(words[3:], 1, f"rotate {joint} {AXIS_NAMES[axis]} by|to ANGLE", path, n)
    try:
        return Rotation(joint, axis, vals[0], relative=mode)
    except ParameterError as e:
        raise FormatError(path, n, str(e)) from None


def _mode(words, count, usage, path, n):
    if not words or words[0].lower() not in ("by", "to"):
        raise FormatError(path, n, f"expected '{usage}' ('by' relative, 'to' absolute)")
    vals = words[1:]
    if len(vals) != count:
        raise FormatError(path, n, f"expected '{usage}': {count} number{'s' if count > 1 else ''}, found {len(vals)}")
    return words[0].lower() == "by", [number(v, path, n, usage.split(" by|to")[0]) for v in vals]


_num = fmt_number  # shortest round-trip text


def operation_text(op) -> str:
    how = "by" if getattr(op, "relative", True) else "to"
    if isinstance(op, Call):
        return f"call {op.command}"
    if isinstance(op, Translation):
        return f"translate {how} {_num(op.x)} {_num(op.y)} {_num(op.z)}"
    if isinstance(op, Positioning):
        return f"position {op.joint} {how} {_num(op.x)} {_num(op.y)} {_num(op.z)}"
    return f"rotate {op.joint} {AXIS_NAMES[op.axis]} {how} {_num(op.angle)}"


def mcom_text(commands, header_comment: str | None = None) -> str:
    """Text of a menu-command file; numbers in shortest round-trip form (save → load is exact)."""
    out = [f"{MAGIC} {VERSION}"]
    if header_comment:
        out += [f"# {line}" for line in header_comment.splitlines()]
    for c in commands:
        out += ["", f"command {c.name}"]
        out += [f"    {operation_text(op)}" for op in c.operations]
        out.append("end")
    return "\n".join(out) + "\n"
