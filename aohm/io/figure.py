"""Reading a figure: joint.file, seg.file and joint.name (formats in docs/formats.md)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from aohm import DATA_DIR
from aohm.errors import FormatError
from aohm.io import bounds
from aohm.policy import MAX_JOINTS, MAX_NESTING_DEPTH, MAX_POLYGON_VERTICES
from aohm.io.header import Header
from aohm.io.text import content_lines, number, numbers, read_text
from aohm.model.limits import JointLimits, RangeLimit, SphericalPolygon
from aohm.model.skeleton import MOTION_KINDS, JointSpec, SegmentShape, Skeleton

FIGURE_MAGIC = "AOHM-FIGURE"
FIGURE_VERSION = 1
FIGURE_HEADER = Header(
    FIGURE_MAGIC,
    FIGURE_VERSION,
    "figure format",
    empty="expected the header '{header}'",
    wrong_magic="expected the header '{header}'",
)
PROPERTIES = ("at", "motion", "pole", "zero", "axis", "theta", "phi", "psi", "polygon", "tip", "flexion-phi")


def parse_joints(text: str, path="joint.file", first_line: int = 1) -> list[JointSpec]:
    """Parse joint.file text into joint specifications, checking the tree it describes."""
    lines = list(content_lines(text, first_line))
    FIGURE_HEADER.check_lines(lines, path, first_line)  # version 1 is the only one: nothing to upgrade
    blocks: list[tuple[int, list[str], dict[str, tuple[int, list[str]]]]] = []
    for n, words in lines[1:]:
        if words[0] == "joint":
            if len(words) != 4 or words[2] != "parent":
                raise FormatError(path, n, "expected 'joint NAME parent PARENT' (PARENT '-' for the root)")
            if len(blocks) >= MAX_JOINTS:
                raise FormatError(
                    path,
                    n,
                    f"more than {MAX_JOINTS} joints: larger than any figure this "
                    f"program reads (the limit is {MAX_JOINTS})",
                )
            blocks.append((n, words, {}))
            continue
        if not blocks:
            raise FormatError(path, n, f"{words[0]!r} before the first 'joint' line")
        key = words[0]
        if key not in PROPERTIES:
            raise FormatError(path, n, f"unknown property {key!r} (expected one of {', '.join(PROPERTIES)})")
        props = blocks[-1][2]
        if key in props:
            raise FormatError(
                path, n, f"{key!r} given twice for joint {blocks[-1][1][1]} (first on line {props[key][0]})"
            )
        props[key] = (n, words[1:])

    specs: list[JointSpec] = []
    seen: dict[str, int] = {}
    for n, words, props in blocks:
        name, parent = words[1], words[3]
        if name in seen:
            raise FormatError(path, n, f"joint {name} defined twice (first on line {seen[name]})")
        seen[name] = n
        specs.append(_joint_spec(path, n, name, None if parent == "-" else parent, props))

    _check_tree(path, specs)
    return specs


def _vec(path, props, key, n, required=True):
    if key not in props:
        if required:
            raise FormatError(path, n, f"missing '{key}' (three numbers)")
        return None
    ln, w = props[key]
    v = tuple(numbers(w, 3, path, ln, key))
    # sums and lengths of bigger numbers overflow to infinity on the way to a pose
    bounds.check_coordinates(v, path, ln, key)  # the one limit of every reader (io/bounds.py)
    return v


def _range(path, props, key, periodic=False):
    if key not in props:
        return None
    ln, w = props[key]
    lo, hi = numbers(w, 2, path, ln, key)
    if lo > hi:
        raise FormatError(path, ln, f"{key} limit: min {lo:g} is greater than max {hi:g}")
    if key == "theta" and not -180 <= lo <= hi <= 180:
        raise FormatError(path, ln, "theta limit must lie within [-180, 180] degrees")
    return RangeLimit(lo, hi, periodic)


def _joint_spec(path, n, name, parent, props) -> JointSpec:
    if "motion" not in props:
        raise FormatError(path, n, f"joint {name}: missing 'motion' (spherical, flexion and/or twist)")
    ln, motions = props["motion"]
    for m in motions:
        if m not in MOTION_KINDS:
            raise FormatError(path, ln, f"unknown motion type {m!r} (expected {', '.join(MOTION_KINDS)})")
    if not motions:
        raise FormatError(path, ln, "motion needs at least one of spherical, flexion, twist")
    if "spherical" in motions and "flexion" in motions:
        raise FormatError(path, ln, "a joint is spherical or flexion, not both")
    position = _vec(path, props, "at", n)
    pole = _vec(path, props, "pole", n)
    zero = _vec(path, props, "zero", n)

    if np.linalg.norm(pole) < 1e-9:
        raise FormatError(path, props["pole"][0], "pole must not be the zero vector")
    p = np.asarray(pole) / np.linalg.norm(pole)
    zr = np.asarray(zero)
    if np.linalg.norm(zr - np.dot(zr, p) * p) < 1e-6:
        raise FormatError(path, props["zero"][0], "zero direction must not be parallel to the pole")
    polygon = None
    if "polygon" in props:
        ln, w = props["polygon"]
        vals = numbers(w, None, path, ln, "polygon")
        if len(vals) % 2:
            raise FormatError(path, ln, "polygon: expected θ φ pairs, found an odd count of numbers")
        if len(vals) // 2 > MAX_POLYGON_VERTICES:
            raise FormatError(
                path,
                ln,
                f"polygon: {len(vals) // 2} vertices, more than the {MAX_POLYGON_VERTICES} a limit polygon may have",
            )
        try:
            polygon = SphericalPolygon(tuple(zip(vals[0::2], vals[1::2])))
        except ValueError as e:
            raise FormatError(path, ln, str(e)) from None
    limits = JointLimits(
        _range(path, props, "theta"), _range(path, props, "phi", periodic=True), _range(path, props, "psi"), polygon
    )
    axis = None
    if "axis" in props:
        ln, w = props["axis"]
        if len(w) != 1:
            raise FormatError(path, ln, "axis: expected one joint name")
        axis = w[0]
    flex = 0.0
    if "flexion-phi" in props:
        ln, w = props["flexion-phi"]
        if len(w) != 1:
            raise FormatError(path, ln, "flexion-phi: expected one number")
        flex = number(w[0], path, ln, "flexion-phi")
        bounds.check_angles(flex, path, ln, "flexion-phi")
    return JointSpec(
        name=name,
        parent=parent,
        position=position,
        motions=tuple(motions),
        pole=pole,
        zero=zero,
        limits=limits,
        axis_child=axis,
        tip=_vec(path, props, "tip", n, False),
        flexion_phi=flex,
        line=n,
    )


def _check_tree(path, specs: list[JointSpec]) -> None:
    names = {s.name: s for s in specs}
    roots = [s for s in specs if s.parent is None]
    if not roots:
        raise FormatError(path, specs[0].line if specs else None, "no root joint (one joint needs 'parent -')")
    if len(roots) > 1:
        raise FormatError(path, roots[1].line, f"a second root joint {roots[1].name} (the root is {roots[0].name})")
    for s in specs:
        if s.parent is not None and s.parent not in names:
            raise FormatError(path, s.line, f"joint {s.name}: unknown parent {s.parent}")
        if s.axis_child is not None and (s.axis_child not in names or names[s.axis_child].parent != s.name):
            raise FormatError(path, s.line, f"joint {s.name}: axis {s.axis_child} is not one of its children")
    # every joint must reach the root, otherwise it sits on a cycle; each joint's depth is
    # worked out once (a walk stops at the first joint already known), so this is linear
    depth: dict[str, int] = {}
    for s in specs:
        trail, cur, on_trail = [], s, set()
        while cur.name not in depth:
            if cur.name in on_trail:
                raise FormatError(path, s.line, f"joint {s.name} is on a cycle of parents")
            on_trail.add(cur.name)
            trail.append(cur.name)
            if cur.parent is None:
                depth[cur.name] = 0
                trail.pop()
                break
            cur = names[cur.parent]
        d = depth[cur.name]
        for name in reversed(trail):
            d += 1
            depth[name] = d
            if d >= MAX_NESTING_DEPTH:
                raise FormatError(
                    path,
                    names[name].line,
                    f"joint {name} hangs {d + 1} joints deep, more than the {MAX_NESTING_DEPTH} this program takes",
                )


def parse_segments(text: str, path="seg.file", joints=None, first_line: int = 1) -> dict[str, SegmentShape]:
    shapes: dict[str, SegmentShape] = {}
    for n, words in content_lines(text, first_line):
        if len(words) not in (3, 11) or (len(words) == 11 and [w.lower() for w in words[3::4]] != ["from", "to"]):
            raise FormatError(
                path,
                n,
                "expected 'JOINT width depth' (box cross-section in cm), optionally "
                "followed by 'from X Y Z to X Y Z' (the box's axis, cm from the joint)",
            )
        name = words[0]
        if joints is not None and name not in joints:
            raise FormatError(path, n, f"segment of unknown joint {name}")
        if name in shapes:
            raise FormatError(path, n, f"segment {name} given twice")
        w, d = numbers(words[1:3], 2, path, n, f"segment {name}")
        if w <= 0 or d <= 0:
            raise FormatError(path, n, f"segment {name}: width and depth must be positive")
        start: tuple[float, float, float] | None = None
        end: tuple[float, float, float] | None = None
        if len(words) == 11:
            sx, sy, sz = numbers(words[4:7], 3, path, n, f"segment {name} from")
            ex, ey, ez = numbers(words[8:11], 3, path, n, f"segment {name} to")
            start, end = (sx, sy, sz), (ex, ey, ez)
            if np.linalg.norm(np.subtract(end, start)) < 1e-6:
                raise FormatError(path, n, f"segment {name}: the box's 'from' and 'to' are the same point")
        shapes[name] = SegmentShape(w, d, start, end)
    return shapes


def parse_names(text: str, path="joint.name", joints=None, first_line: int = 1) -> dict[str, str]:
    out: dict[str, str] = {}
    for n, words in content_lines(text, first_line):
        if len(words) < 2:
            raise FormatError(path, n, "expected 'JOINT Name shown in the interface'")
        if joints is not None and words[0] not in joints:
            raise FormatError(path, n, f"name for unknown joint {words[0]}")
        if words[0] in out:
            raise FormatError(path, n, f"joint {words[0]} named twice")
        out[words[0]] = " ".join(words[1:])
    return out


def build_skeleton(
    joint_text: str,
    joint_path="joint.file",
    seg_text: str | None = None,
    seg_path="seg.file",
    name_text: str | None = None,
    name_path="joint.name",
    first_line: int = 1,
    seg_first_line: int = 1,
    name_first_line: int = 1,
) -> Skeleton:
    specs = parse_joints(joint_text, joint_path, first_line)
    names = {s.name for s in specs}
    shapes = parse_segments(seg_text, seg_path, names, seg_first_line) if seg_text is not None else None
    display = parse_names(name_text, name_path, names, name_first_line) if name_text is not None else {}
    if display:
        specs = [replace(s, display_name=display.get(s.name)) for s in specs]
    try:
        return Skeleton(specs, shapes, source=str(joint_path))
    except ValueError as e:
        raise FormatError(joint_path, None, str(e)) from None


def load_skeleton(joint_path) -> Skeleton:
    """Load a figure from its NAME.file with NAME.seg beside it if present. A file named
    joint.file also takes seg.file (when there is no joint.seg) and joint.name beside it; the
    folder's seg.file and joint.name belong to its joint.file, not to other figures there."""
    joint_path = Path(joint_path)
    folder = joint_path.parent
    names = folder / "joint.name"
    joint_text = read_text(joint_path, header=FIGURE_HEADER)  # first: a name the system refuses is reported here
    seg = joint_path.with_suffix(".seg")
    if not _exists(seg) and joint_path.name == "joint.file":
        seg = folder / "seg.file"
    return build_skeleton(
        joint_text,
        joint_path,
        read_text(seg) if _exists(seg) else None,
        seg,
        read_text(names) if _exists(names) and joint_path.name == "joint.file" else None,
        names,
    )


def _exists(p: Path) -> bool:
    try:
        return p.exists()
    except OSError:  # a name too long to have a companion file
        return False


_default: Skeleton | None = None


def default_skeleton() -> Skeleton:
    """The built-in 18-joint human figure of data/joint.file (loaded once)."""
    global _default
    if _default is None:
        _default = load_skeleton(DATA_DIR / "joint.file")
    return _default
