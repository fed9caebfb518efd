"""Writing a figure back as joint.file text (the format ``aohm.io.figure`` reads).

Films of imported captures carry their own figure ('figure embedded', aohm/io/film.py), so
every Skeleton must be expressible as joint.file text. Numbers are written with Python's
shortest round-trip repr: text → Skeleton → text → Skeleton gives identical arrays.
"""

from __future__ import annotations

import numpy as np

from aohm.io.atomic import write_atomic
from aohm.io.figure import FIGURE_HEADER
from aohm.io.text import fmt_number
from aohm.model.skeleton import Skeleton


def _num(x: float) -> str:
    return fmt_number(x, signed_zero=False)


def _vec(v) -> str:
    return " ".join(_num(x) for x in v)


def figure_text(skeleton: Skeleton, comment: str | None = None) -> str:
    """joint.file text of ``skeleton``: every joint with its rest position, motions, limit
    frame, limits, axis child and tip, parents before children."""
    out = [FIGURE_HEADER.line]
    if comment:
        out += [f"# {line}" if line else "#" for line in comment.splitlines()]
    for s in skeleton.specs:
        out.append("")
        out.append(f"joint {s.name} parent {s.parent or '-'}")
        out.append(f"    at      {_vec(s.position)}")
        out.append(f"    motion  {' '.join(s.motions)}")
        out.append(f"    pole    {_vec(s.pole)}")
        out.append(f"    zero    {_vec(s.zero)}")
        if s.axis_child is not None:
            out.append(f"    axis    {s.axis_child}")
        lim = s.limits
        for key, r in (("theta", lim.theta), ("phi", lim.phi), ("psi", lim.psi)):
            if r is not None:
                out.append(f"    {key:<7} {_num(r.lo)} {_num(r.hi)}")
        if lim.polygon is not None:
            out.append("    polygon " + "   ".join(f"{_num(t)} {_num(p)}" for t, p in lim.polygon.vertices))
        if s.flexion_phi:
            out.append(f"    flexion-phi {_num(s.flexion_phi)}")
        if s.tip is not None:
            out.append(f"    tip     {_vec(s.tip)}")
    return "\n".join(out) + "\n"


def segment_text(skeleton: Skeleton) -> str:
    """seg.file text of ``skeleton``: the box cross-section (width, depth) of every segment, and
    where a box is placed other than along its segment, its axis ('from X Y Z to X Y Z')."""
    out = []
    for i, (n, (w, d)) in enumerate(zip(skeleton.names, skeleton.segment_shapes)):
        line = f"{n} {_num(w)} {_num(d)}"
        ends = getattr(skeleton, "box_ends", None)
        if ends is not None and not (
            np.array_equal(ends[i, 0], np.zeros(3)) and np.array_equal(ends[i, 1], skeleton.segment_vectors[i])
        ):
            line += f" from {_vec(ends[i, 0])} to {_vec(ends[i, 1])}"
        out.append(line + "\n")
    return "".join(out)


def names_text(skeleton: Skeleton) -> str | None:
    """joint.name text of the joints that have a display name, or None if none has one."""
    rows = [
        f"{s.name} {' '.join(s.display_name.split())}\n"
        for s in skeleton.specs
        if s.display_name and s.display_name.split()
    ]
    return "".join(rows) or None


def save_figure(film, path, progress=None, comment: str | None = None) -> list[str]:
    """Write the figure of ``film`` as a joint.file (atomically), e.g. to look at the skeleton a
    capture brings. A figure file holds the figure alone, in its initial orientation: the
    motion is what it drops."""
    write_atomic(path, figure_text(film.skeleton, comment=comment))
    return [
        f"the motion ({len(film)} frame{'' if len(film) == 1 else 's'}): a figure file holds the figure "
        "in its initial orientation"
    ]
