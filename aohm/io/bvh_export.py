"""BVH export: films out for Blender & co. (the import is ``aohm.io.bvh``).

Export (``save_bvh``): Y up (the world of docs/design.md section 3), centimetres, root channels
"Xposition Yposition Zposition Zrotation Xrotation Yrotation", every other joint
"Zrotation Xrotation Yrotation" (R = Rz·Rx·Ry, degrees), root OFFSET 0 0 0 so readers that
add the OFFSET to the position channels and readers that replace it agree.
Position channels below the root (a joint that slides, ``Film.shifts``) are written back as
channels. ``save_bvh`` returns what BVH has no place for (limits, motion types, key marks).
Details and decisions: docs/formats.md.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aohm.errors import FormatError
from aohm.io import bounds
from aohm.io.atomic import SaveError, write_atomic
from aohm.io.bvh import IMPORTED_MOTIONS, capture_film
from aohm.io.bvh_parse import parse_bvh
from aohm.io.text import fmt_number
from aohm.model.film import Film
from aohm.model.rotation import joint_rotations
from aohm.model.skeleton import Skeleton
from aohm.policy import MAX_COORDINATE

#: What the exporter writes, for the export message and the docs.
EXPORT_ROTATION_CHANNELS = ("Zrotation", "Xrotation", "Yrotation")
EXPORT_CONVENTIONS = (
    "Y up, centimetres, rotations in degrees with channel order "
    "Zrotation Xrotation Yrotation (R = Rz·Rx·Ry, intrinsic); the root also has "
    "Xposition Yposition Zposition and OFFSET 0 0 0; a joint that slides has position channels too"
)


# --- writing ---------------------------------------------------------------------------------


def euler_zxy_degrees(r: np.ndarray) -> np.ndarray:
    """(z, x, y) degrees with R = Rz(z)·Rx(x)·Ry(y), for rotations (..., 3, 3).

    x from the third row (well conditioned: atan2 against the row's length), y from the same
    row, then z from the residual R·(Rx(x)·Ry(y))ᵀ = Rz(z): that keeps the product exact even
    at gimbal lock (x = ±90°), where y alone is undetermined and z absorbs the difference.
    """
    x = np.arctan2(r[..., 2, 1], np.hypot(r[..., 2, 0], r[..., 2, 2]))
    y = np.arctan2(-r[..., 2, 0], r[..., 2, 2])
    cy, sy = np.cos(y), np.sin(y)
    z = np.arctan2(r[..., 1, 0] * cy + r[..., 1, 2] * sy, r[..., 0, 0] * cy + r[..., 0, 2] * sy)
    return np.degrees(np.stack([z, x, y], axis=-1))


_num = fmt_number  # shortest round-trip text


def _hierarchy(skeleton: Skeleton) -> list[str]:
    out = ["HIERARCHY"]
    sk = skeleton
    offsets = sk.offsets
    tips = {int(j): sk.effector_offsets[k] for k, j in enumerate(sk.effector_joints)}
    stack: list[tuple[str, int, int]] = [("open", 0, 0)]
    while stack:
        what, i, depth = stack.pop()
        pad = "\t" * depth
        if what == "close":
            out.append(f"{pad}}}")
            continue
        out.append(f"{pad}{'ROOT' if i == 0 else 'JOINT'} {sk.names[i]}")
        out.append(f"{pad}{{")
        off = np.zeros(3) if i == 0 else offsets[i]
        out.append(f"{pad}\tOFFSET {off[0]:.6f} {off[1]:.6f} {off[2]:.6f}")
        chans = ("Xposition", "Yposition", "Zposition") * bool(i == 0 or sk.translating[i]) + EXPORT_ROTATION_CHANNELS
        out.append(f"{pad}\tCHANNELS {len(chans)} {' '.join(chans)}")
        if i in tips or not sk.children[i]:
            t = tips.get(i, np.zeros(3))
            out += [f"{pad}\tEnd Site", f"{pad}\t{{", f"{pad}\t\tOFFSET {t[0]:.6f} {t[1]:.6f} {t[2]:.6f}", f"{pad}\t}}"]
        stack.append(("close", i, depth))
        stack.extend(("open", c, depth + 1) for c in reversed(sk.children[i]))
    return out


def dropped_by_bvh(film: Film) -> list[str]:
    """What of this film BVH has no place for (for the export message)."""
    sk = film.skeleton
    out = []
    limited = [
        n
        for n, lim in zip(sk.names, sk.limits)
        if any(x is not None for x in (lim.theta, lim.phi, lim.psi, lim.polygon))
    ]
    if limited:
        out.append(f"joint limits of {len(limited)} joints (BVH has no joint limits)")
    typed = [n for n, m in zip(sk.names, sk.motions) if set(m) - {"translation"} != set(IMPORTED_MOTIONS)]
    if typed:
        out.append(
            f"motion types of {len(typed)} joints (flexion / spherical / twist): every joint is "
            "written with three rotation channels"
        )
    if len(film) and not film.keys.all():
        out.append("key-frame marks (BVH has none: all frames are written and read back as key-frames)")
    if any(d != n for d, n in zip(sk.display_names, sk.names)):
        out.append("display names of the joints (joint.name)")
    return out


def bvh_text(film: Film, progress=None) -> str:
    """The BVH text of a film (see the module docstring for the conventions)."""
    sk = film.skeleton
    if progress:
        progress(0.0)
    lines = _hierarchy(sk)
    f = len(film)
    lines += ["MOTION", f"Frames: {f}", f"Frame Time: {_num(1.0 / film.fps)}"]
    euler = euler_zxy_degrees(joint_rotations(sk, film.angles))  # (F, J, 3), skeleton (= DFS) order
    if progress:
        progress(0.4)
    # channel columns in the hierarchy's (= the skeleton's) order: the root's position, then
    # per joint its position if it slides (a position channel replaces the OFFSET), its rotation
    cols = [film.roots]
    for i in range(len(sk)):
        if i and sk.translating[i]:
            cols.append(sk.offsets[i] + (film.shifts[:, i] if film.shifts is not None else 0.0) + np.zeros((f, 3)))
        cols.append(euler[:, i])
    data = np.concatenate(cols, axis=1) if f else np.zeros((0, 0))
    text = "\n".join(lines) + "\n"
    if f:
        # one formatting call for the whole block, not one per frame
        row = " ".join(["%.6f"] * data.shape[1]) + "\n"
        text += (row * f) % tuple(data.ravel().tolist())
    if progress:
        progress(0.9)
    return text


def save_bvh(film: Film, path, progress=None) -> list[str]:
    """Write ``film`` as BVH (atomically: a failed save leaves the old file). Returns what the
    format drops, for the message (see also ``export_message``)."""
    text = bvh_text(film, progress)
    problem = readable_problem(film, text, path)
    if problem:
        raise SaveError(f"{path}: not saved: {problem}")
    write_atomic(path, text)
    if progress:
        progress(1.0)
    return dropped_by_bvh(film)


#: Far inside the one limit (``aohm.io.bounds``), sums of the written offsets and slides cannot
#: leave it: only a film with numbers beyond this is read back before it is written.
_SURELY_READABLE = MAX_COORDINATE / 8


def readable_problem(film: Film, text: str, path) -> str | None:
    """Why the BVH reader would refuse ``text`` (the BVH of ``film``), or None: no writer writes
    what the program cannot open again. A film's own numbers out of the one limit are said at
    once; a film far inside it is readable by construction; one near the limit (offsets that add
    up to more than it, a slide from -1e12 to +1e12, ...) is read back to be sure."""
    problem = bounds.film_problem(film)
    if problem:
        return problem
    sk = film.skeleton
    near = [
        np.abs(film.roots).max(initial=0.0),
        np.abs(sk.rest_positions).max(initial=0.0),
        np.abs(film.shifts).max(initial=0.0) if film.shifts is not None else 0.0,
        np.abs(sk.effector_offsets).max(initial=0.0) if len(sk.effector_joints) else 0.0,
    ]
    if max(near) <= _SURELY_READABLE:
        return None
    try:
        capture_film(parse_bvh(text, path), path)
    except FormatError as e:
        return f"the BVH reader would refuse what this film becomes in BVH ({e.message})"
    return None


def export_message(path, film: Film, dropped: list[str], scale: float = 1.0) -> str:
    """The message to show after an export: what was written, how, and what was dropped.
    ``scale``: the factor the lengths were multiplied by before writing (``aohm convert --scale``),
    so the file is no longer in centimetres and the message must not say it is."""
    n = len(film)
    conventions = EXPORT_CONVENTIONS
    if scale != 1.0:
        conventions = conventions.replace("centimetres", f"lengths in centimetres × {scale:g} (--scale)", 1)
    msg = (
        f"wrote {Path(path)}: {n} frame{'' if n == 1 else 's'} at {film.fps:g} fps, {len(film.skeleton)} joints; "
        f"{conventions}."
    )
    if dropped:
        msg += " Not part of BVH, so not written: " + "; ".join(dropped) + "."
    return msg
