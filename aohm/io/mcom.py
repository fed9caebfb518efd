"""The m-com file: menu commands as human-editable text (docs/formats.md).

    AOHM-MENU-COMMANDS 1
    command STEP-RIGHT
        rotate RHIP theta to 30.1      # absolute: set θ
        rotate RKNEE theta by 60       # relative: add to θ
        rotate LHIP flexion to 30      # an anatomical axis (docs/design.md), the others held
        translate by 0 -5 0            # move the whole body
        position RWRIST to -20 120 45  # reach solver; 'by' = from where the joint is now
        position RWRIST.end by 0 10 0  # an end-effector (hand, foot, head end) may be positioned too
        call HANDS-ON-HIPS             # another menu command
        support LANKLE RANKLE          # the body placed on what holds it up (the feet here)
    end

The format reads into plain records (:class:`CommandText`, :class:`OperationText`: what the
file says, checked word by word); the motion layer makes its menu commands of them
(``aohm.motion.library``), so this module needs nothing above the model. Writing takes any
commands whose operations have the motion's ``kind``, ``parameters`` and fields (rotate:
joint, axis, (angle,); translate: (x, y, z); position: joint, (x, y, z); call: command;
support: joints; each with ``relative``): the records read and the motion's operations alike.

Every broken command becomes one :class:`FormatError` (file and line) and is skipped; the rest
of the file still loads. Calls are checked by the library once all files are read, because a
user command may call a system command defined in another file.
"""

from __future__ import annotations

import re
import textwrap
from dataclasses import dataclass, field

from aohm.errors import FormatError
from aohm.io.atomic import write_atomic
from aohm.policy import MAX_MENU_COMMANDS
from aohm.io.header import Header
from aohm.io.text import fmt_number, number, read_text
from aohm.model import anatomy

MAGIC = "AOHM-MENU-COMMANDS"
VERSION = 1
MCOM_HEADER = Header(
    MAGIC,
    VERSION,
    "menu-command file",
    empty="not a menu-command file: the first line must be '{header}'",
    wrong_magic="not a menu-command file: the first line must be '{header}'",
    wrong_version="unsupported {noun} version {version_or_none}; this program reads {reads}",
)
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")
OPERATIONS = ("rotate", "translate", "position", "call", "support")
#: the words the file may use for an axis (1 θ, 2 φ, 3 ψ: the thesis's axis numbers) and the one it writes
AXIS_WORDS = {"theta": 1, "θ": 1, "1": 1, "phi": 2, "φ": 2, "2": 2, "psi": 3, "ψ": 3, "3": 3}
AXIS_NAMES = {1: "theta", 2: "phi", 3: "psi"}
#: the anatomical axes a rotation may name instead (aohm.model.anatomy: flexion, abduction, ...)
ANATOMICAL_WORDS = anatomy.AXIS_WORDS


class UnknownCommandJoint(FormatError):
    """A command names a joint the figure does not have (the command is skipped): another
    figure, such as a capture, reading the default figure's commands."""

    def __init__(self, path, line: int, joint: str, joints):
        self.joint = joint
        super().__init__(path, line, f"unknown joint {joint!r} (the figure has {', '.join(joints)})")


@dataclass(frozen=True)
class OperationText:
    """One operation line: ``kind`` is rotate | translate | position | call | support."""

    kind: str
    values: tuple[float, ...] = ()  # rotate: (angle,); translate, position: (x, y, z); call: ()
    relative: bool = True  # 'by' (True) or 'to'
    joint: str | None = None  # rotate, position
    axis: int | str | None = None  # rotate: 1 θ, 2 φ, 3 ψ, or an anatomical axis ('flexion')
    command: str | None = None  # call: the called command's name (upper case)
    joints: tuple[str, ...] = ()  # support: the joints (or end-effectors) that hold the body up

    @property
    def parameters(self) -> tuple[float, ...]:
        """The numbers, as the motion's operations name them (what CHANGE-PAR edits)."""
        return self.values


@dataclass
class CommandText:
    """One 'command NAME … end' block: its name (upper case: names are case-insensitive), the
    line of its 'command' line and the line of each operation."""

    name: str
    line: int
    operations: list[OperationText] = field(default_factory=list)
    op_lines: list[int] = field(default_factory=list)
    #: what the command does, in its author's words: the comment lines just above its 'command'
    #: line (no blank line between) and a comment on that line itself; DO-COM shows it
    description: str = ""


def valid_name(name: str) -> bool:
    return bool(NAME_RE.match(name)) and name.lower() not in ("end", "command")


def parse_mcom(
    text: str, path="m-com.file", *, joints=None, points=None
) -> tuple[list[CommandText], list[FormatError]]:
    """Commands of one file and the errors of the broken ones (each skipped). ``joints``: the
    names a rotation or positioning may name; ``points``: the end-effectors a positioning may
    name besides."""
    commands: list[CommandText] = []
    errors: list[FormatError] = []
    seen: set[str] = set()
    raw_lines = text.splitlines()
    lines = [(n, raw.split("#", 1)[0].split()) for n, raw in enumerate(raw_lines, start=1)]
    lines = [(n, w) for n, w in lines if w]
    try:
        MCOM_HEADER.check_lines(lines, path)  # version 1 is the only one: nothing to upgrade
    except FormatError as e:
        return [], [e]
    current: CommandText | None = None
    broken: FormatError | None = None

    def close(line_no: int | None):
        nonlocal current, broken
        if current is not None:
            if broken is None and not current.operations:
                broken = FormatError(path, current.line, f"command {current.name} has no operations")
            if broken is not None:
                broken.command = current.name  # so asking for it by name can say why it is missing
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
                errors.append(
                    FormatError(
                        path,
                        n,
                        f"more than {MAX_MENU_COMMANDS} commands in one file (the "
                        "limit); the rest of the file is not read",
                    )
                )
                current = None
                break
            if current is not None:
                broken = broken or FormatError(path, current.line, f"command {current.name} has no 'end' line")
                close(n)
            if len(words) != 2 or not valid_name(words[1]):
                current = CommandText("?", n)
                broken = FormatError(path, n, "expected 'command NAME' (letters, digits, - _ . +)")
                continue
            current = CommandText(words[1].upper(), n, description=description_above(raw_lines, n))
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


def description_above(raw_lines: list[str], n: int) -> str:
    """The comment block right above line ``n`` (1-based) — full comment lines up to the first
    blank or other line — and a comment on line ``n`` itself, joined as one text."""
    block = []
    i = n - 2
    while i >= 0 and raw_lines[i].strip().startswith("#"):
        block.append(raw_lines[i].strip().lstrip("#").strip())
        i -= 1
    block.reverse()
    own = raw_lines[n - 1].split("#", 1)
    if len(own) == 2 and own[1].strip():
        block.append(own[1].strip())
    return " ".join(line for line in block if line)


def parse_operation(words, path, n, joints=None, points=None) -> OperationText:
    key = words[0].lower()
    if key not in OPERATIONS:
        raise FormatError(path, n, f"unknown operation {words[0]!r}; expected one of {', '.join(OPERATIONS)}")
    if key == "call":
        if len(words) != 2:
            raise FormatError(path, n, "expected 'call COMMAND'")
        return OperationText("call", command=words[1].upper())
    if key == "support":
        if len(words) < 2:
            raise FormatError(path, n, "expected 'support JOINT ...': the joints that hold the body up")
        known = None if joints is None else tuple(joints) + tuple(points or ())
        for name in words[1:]:
            if known is not None and name not in known:
                raise UnknownCommandJoint(path, n, name, joints)
        return OperationText("support", joints=tuple(words[1:]))
    if key == "translate":
        mode, vals = _mode(words[1:], 3, "translate by|to X Y Z", path, n)
        return OperationText("translate", tuple(vals), mode)
    if len(words) < 2:
        raise FormatError(path, n, f"{key}: the joint name is missing")
    joint = words[1]
    known = joints if joints is None or key != "position" else tuple(joints) + tuple(points or ())
    if known is not None and joint not in known:
        raise UnknownCommandJoint(path, n, joint, joints)
    if key == "position":
        mode, vals = _mode(words[2:], 3, f"position {joint} by|to X Y Z", path, n)
        return OperationText("position", tuple(vals), mode, joint)
    axis = _rotation_axis(joint, words[2] if len(words) > 2 else None, path, n)
    mode, vals = _mode(words[3:], 1, f"rotate {joint} {axis_name(axis)} by|to ANGLE", path, n)
    return OperationText("rotate", tuple(vals), mode, joint, axis)


def _rotation_axis(joint: str, word: str | None, path, n) -> int | str:
    """1, 2, 3 (θ, φ, ψ) or an anatomical axis the joint has ('flexion'); else FormatError."""
    if word is not None and word.lower() in AXIS_WORDS:
        return AXIS_WORDS[word.lower()]
    if word is not None and word.lower() in ANATOMICAL_WORDS:
        word = word.lower()
        has = anatomy.axis_words(joint)
        if has is None:
            raise FormatError(
                path, n, f"rotate {joint}: {joint} has no anatomical axes, so no {word} (use theta, phi or psi)"
            )
        if word not in has:
            raise FormatError(
                path, n, f"rotate {joint}: {joint} has no {word}; its anatomical axes are {', '.join(has)}"
            )
        return word
    found = word if word is not None else "nothing"
    raise FormatError(
        path,
        n,
        f"rotate {joint}: expected the axis theta, phi or psi (or 1, 2, 3) or an "
        f"anatomical axis ({', '.join(ANATOMICAL_WORDS)}), found {found!r}",
    )


def axis_name(axis: int | str) -> str:
    """The word a file writes for a rotation's axis."""
    return AXIS_NAMES[axis] if isinstance(axis, int) else axis


def _mode(words, count, usage, path, n):
    if not words or words[0].lower() not in ("by", "to"):
        raise FormatError(path, n, f"expected '{usage}' ('by' relative, 'to' absolute)")
    vals = words[1:]
    if len(vals) != count:
        raise FormatError(path, n, f"expected '{usage}': {count} number{'s' if count > 1 else ''}, found {len(vals)}")
    return words[0].lower() == "by", [number(v, path, n, usage.split(" by|to")[0]) for v in vals]


_num = fmt_number  # shortest round-trip text


def operation_text(op) -> str:
    """One operation line of an OperationText or of a motion operation (same kind and fields)."""
    how = "by" if getattr(op, "relative", True) else "to"
    numbers = " ".join(_num(v) for v in op.parameters)
    if op.kind == "call":
        return f"call {op.command}"
    if op.kind == "support":
        return f"support {' '.join(op.joints)}"
    if op.kind == "translate":
        return f"translate {how} {numbers}"
    if op.kind == "position":
        return f"position {op.joint} {how} {numbers}"
    return f"rotate {op.joint} {axis_name(op.axis)} {how} {numbers}"


def mcom_text(commands, header_comment: str | None = None) -> str:
    """Text of a menu-command file; numbers in shortest round-trip form (save → load is exact)."""
    out = [MCOM_HEADER.line]
    if header_comment:
        out += [f"# {line}" for line in header_comment.splitlines()]
    for c in commands:
        out.append("")
        out += [f"# {line}" for line in _wrapped(getattr(c, "description", ""))]
        out.append(f"command {c.name}")
        out += [f"    {operation_text(op)}" for op in c.operations]
        out.append("end")
    return "\n".join(out) + "\n"


def _wrapped(text: str, width: int = 92) -> list[str]:
    """A description as comment lines of at most ``width`` characters."""
    return textwrap.wrap(" ".join(str(text or "").split()), width) if text else []


def read_mcom(path, progress=None, *, joints=None, points=None) -> tuple[list[CommandText], list[FormatError]]:
    """A menu-command file read: its commands and the errors of the skipped ones. A file that
    cannot be read at all is one error and no commands."""
    try:
        text = read_text(path)
    except FormatError as e:
        return [], [e]
    return parse_mcom(text, path, joints=joints, points=points)


def save_mcom(commands, path, progress=None, comment: str | None = None) -> list[str]:
    """Write ``commands`` atomically (a failed save keeps the old file); nothing is dropped."""
    write_atomic(path, mcom_text(commands, comment))
    return []
