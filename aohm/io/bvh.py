"""BVH import: captured motion in as a film (the export, films out for Blender & co., is
``aohm.io.bvh_export``).

Import (``load_bvh``): every BVH joint becomes a 3-degree-of-freedom joint ("spherical twist",
no limits) of a new Skeleton. BVH gives each joint a local rotation R (its channels applied
in the listed order, intrinsic: "Zrotation Xrotation Yrotation" is R = Rz·Rx·Ry); our joint
rotation is R = L · S(θ, φ, ψ) · S(θ0, φ0, 0)ᵀ · Lᵀ (docs/design.md section 3), so each joint's
limit frame L is chosen with its pole along the segment's rest direction (θ0 = 0) and the
state is read off S = Lᵀ · R · L · S0 with a swing-twist inverse that stays exact at the
antipode of the pole (θ = 180°, where φ is undefined and ψ carries the whole rotation).
Rest offsets are the same in both models (BVH offsets are in the parent's frame, which is the
world at rest), so forward kinematics of the film reproduces the capture's joint positions.

Position channels below the root (a still ``Root`` above hips that carry the body's motion, or
six channels on every joint) are kept: such a joint gets the motion ``translation`` and the
film a per-frame shift of its offset (``Film.shifts``: channel value − frame-1 value, so the
rest figure is the capture's first frame's). The export writes those channels back.
What cannot be carried over is said, never hidden: ``read_bvh`` returns notes (renamed joints,
several ROOTs under one).
Details and decisions: docs/formats.md.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from aohm.errors import FormatError
from aohm.io import bounds
from aohm.policy import MAX_COORDINATE
from aohm.io.bvh_parse import BvhCapture, parse_bvh
from aohm.io.text import read_text
from aohm.model.body_shapes import body_shapes
from aohm.model.film import Film
from aohm.model.rotation import swing_twist, swing_twist_from_images
from aohm.model.skeleton import JointSpec, Skeleton

#: Name of the joint that holds several BVH ROOTs (our Skeleton has one root).
SYNTHETIC_ROOT = "BVH_ROOTS"
IMPORTED_MOTIONS = ("spherical", "twist")


@dataclass
class BvhImport:
    """A capture read as a film, plus what the import could not carry over exactly."""

    film: Film
    notes: list[str] = field(default_factory=list)
    bvh_names: dict[str, str] = field(default_factory=dict)  # our joint name -> name in the file


# --- reading ---------------------------------------------------------------------------------


def load_bvh(path, progress=None) -> Film:
    """A BVH file as a film on its own skeleton. ``progress``: callable(fraction 0..1) or None;
    an exception raised by it (a cancel button) aborts the import."""
    return read_bvh(path, progress).film


def read_bvh(path, progress=None) -> BvhImport:
    if progress:
        progress(0.0)
    text = read_text(path)
    capture = parse_bvh(text, path, progress)
    out = capture_film(capture, path)
    if progress:
        progress(1.0)
    return out


def _our_names(names: list[str]) -> list[str]:
    """Joint names usable in joint.file and film text (no spaces or '#'), made unique."""
    out, seen = [], set()
    for i, n in enumerate(names):
        base = re.sub(r"[\s#]+", "_", n.strip()) or f"JOINT{i + 1}"
        if base == "-":
            base = f"JOINT{i + 1}"
        name, k = base, 2
        while name in seen:
            name, k = f"{base}_{k}", k + 1
        seen.add(name)
        out.append(name)
    return out


def _local_translations(capture: BvhCapture) -> tuple[list[np.ndarray], list[bool]]:
    """Per joint: translation from its parent in every frame, (F, 3) or (1, 3) when fixed.

    A position channel replaces that component of the OFFSET (what Blender and bvhio do, and
    what makes the root's channels its world position)."""
    motion = capture.motion
    out, moving = [], []
    for j in capture.joints:
        assert j.offset is not None  # the parser refuses a joint without its OFFSET
        cols = [("XYZ".index(c[0]), j.first_column + i) for i, c in enumerate(j.channels) if c.endswith("position")]
        if not cols or len(motion) == 0:
            out.append(j.offset[None].copy())
            moving.append(False)
            continue
        t = np.repeat(j.offset[None], len(motion), axis=0)
        for k, col in cols:
            t[:, k] = motion[:, col]
        out.append(t)
        moving.append(True)
    return out, moving


def rotate_by_channels(capture: BvhCapture, vectors: np.ndarray, then: np.ndarray | None = None) -> np.ndarray:
    """R_j(f) · vectors[j, v] for every frame f, joint j and vector v: (F, J, V, 3); with
    ``then`` (J, 3, 3), the rows (R_j(f) · vectors[j, v])ᵀ · then[j] instead.

    R_j is the product of the joint's rotation channels in the listed order (intrinsic), so a
    vector meets the last channel first. Only the images of the vectors the joint states need
    are computed, never the matrices: joints sharing a channel order go together, all frames
    at once, the three coordinates kept as separate (F, Jg, V) arrays so that each channel is
    four multiplies and two adds over contiguous memory, and ``then`` nine more."""
    motion = capture.motion
    f = len(motion)
    start = vectors if then is None else np.einsum("jvd,jdc->jvc", vectors, then)
    out = np.broadcast_to(start, (f,) + vectors.shape).copy()
    groups: dict[tuple[str, ...], list[tuple[int, list[int]]]] = {}
    for i, j in enumerate(capture.joints):
        cols = [j.first_column + k for k, c in enumerate(j.channels) if c.endswith("rotation")]
        if cols:
            axes = tuple(c[0] for c in j.channels if c.endswith("rotation"))
            groups.setdefault(axes, []).append((i, cols))
    for axes, members in groups.items():
        idx = np.array([m[0] for m in members])
        ang = np.radians(motion[:, np.array([m[1] for m in members])])  # (F, Jg, k)
        cos, sin = np.cos(ang)[..., None], np.sin(ang)[..., None]  # (F, Jg, k, 1)
        xyz = [np.broadcast_to(vectors[idx, :, d], (f,) + vectors[idx, :, d].shape) for d in range(3)]
        for k in range(len(axes) - 1, -1, -1):
            i = "XYZ".index(axes[k])
            a, b = (i + 1) % 3, (i + 2) % 3
            c, s_ = cos[:, :, k], sin[:, :, k]
            xyz[a], xyz[b] = c * xyz[a] - s_ * xyz[b], s_ * xyz[a] + c * xyz[b]
        if then is not None:
            m = then[idx]  # (Jg, 3, 3)
            xyz = [
                xyz[0] * m[None, :, 0, col, None]
                + xyz[1] * m[None, :, 1, col, None]
                + xyz[2] * m[None, :, 2, col, None]
                for col in range(3)
            ]
        out[:, idx] = np.stack(xyz, axis=-1)
    return out


def frame_rate(capture: BvhCapture) -> float:
    """Frames per second from Frame Time. Files write 1/n rounded (0.033333, .0083333): when the
    written value is 1/n to the digits given, the rate is n exactly, else 1/Frame Time."""
    ft = capture.frame_time
    n = round(1.0 / ft)
    digits = capture.frame_time_text.split("e")[0].split("E")[0]
    decimals = len(digits.split(".")[1]) if "." in digits else 0
    # only long decimals are read as rounded: 'Frame Time: 0.3' means 0.3 s, not 1/3
    tol = 0.5 * 10.0**-decimals if decimals >= 4 and "e" not in capture.frame_time_text.lower() else 1e-12 * ft
    if n >= 1 and abs(ft - 1.0 / n) <= tol:
        return float(n)
    return 1.0 / ft


def _zero_for(pole: np.ndarray) -> tuple[float, float, float]:
    """φ = 0 direction: forward (+Z) unless the segment itself runs along Z, then up (+Y)."""
    return (0.0, 0.0, 1.0) if abs(pole[2]) < 0.9 else (0.0, 1.0, 0.0)


def capture_film(capture: BvhCapture, path="capture.bvh") -> BvhImport:
    """Turn a parsed capture into a film on its own skeleton (see the module docstring)."""
    joints = capture.joints
    n = len(joints)
    frames = len(capture.motion)
    names = _our_names([j.name for j in joints])
    notes: list[str] = []
    trans, moving = _local_translations(capture)
    roots = [i for i, j in enumerate(joints) if j.parent < 0]
    synthetic = len(roots) > 1

    # translations in our tree: BVH roots under a synthetic root move with the first root
    if synthetic:
        first = np.broadcast_to(trans[roots[0]], (max(frames, 1), 3))
        base = first - first[:1]  # body translation, 0 at frame 1
        for r in roots:
            trans[r] = np.broadcast_to(trans[r], base.shape) - base
            moving[r] = True
        body = base[:frames]
    else:
        body = np.broadcast_to(trans[roots[0]], (frames, 3)).copy()

    offsets = np.empty((n, 3))
    # joints below our root with position channels slide: their shift is the channel value
    # less the frame-1 value, which is the offset of the figure's rest pose
    sliding = [i for i, j in enumerate(joints) if (j.parent >= 0 or synthetic) and moving[i]]
    for i in range(len(joints)):
        offsets[i] = trans[i][0]
    # rest positions in the world (= every parent's frame at rest)
    rest = np.empty((n, 3))
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused just below
        for i, j in enumerate(joints):
            rest[i] = offsets[i] if j.parent < 0 else rest[j.parent] + offsets[i]
    far = ~(np.abs(rest) <= MAX_COORDINATE).all(axis=1)  # NaN and infinity included
    if far.any():
        k = int(np.argmax(far))
        raise FormatError(
            path,
            joints[k].line,
            f"joint {joints[k].name}: its offsets add up to a place beyond "
            f"±{MAX_COORDINATE:g}, the largest coordinate this program takes",
        )
    for i, j in enumerate(joints):  # an End Site's tip is a place too: the same one limit
        with np.errstate(over="ignore", invalid="ignore"):
            tip = rest[i] + j.end_site if j.end_site is not None else None
        if tip is not None and not bounds.coordinate_ok(tip):
            raise FormatError(
                path,
                j.end_site_line or j.line,
                f"End Site of joint {j.name}: its tip is beyond ±{MAX_COORDINATE:g}, {bounds.COORDINATE_NOTE}",
            )
    scale = max(float(np.ptp(rest, axis=0).max()) if n > 1 else 0.0, 1.0)
    eps = 1e-9 * scale

    specs: list[JointSpec] = []
    poles = np.empty((n, 3))
    top = _unique(SYNTHETIC_ROOT, names) if synthetic else None
    if synthetic:
        specs.append(_synthetic_spec(top, names, roots, rest, eps))
    for i, j in enumerate(joints):
        axis = None
        seg = np.zeros(3)
        if j.children:
            lengths = np.linalg.norm(offsets[j.children], axis=1)
            axis = j.children[int(np.argmax(lengths))]  # the longest child offset; first on ties
            seg = offsets[axis]
        elif j.end_site is not None:
            seg = j.end_site
        if np.linalg.norm(seg) > eps:
            pole = seg / np.linalg.norm(seg)
        elif j.parent >= 0 and np.linalg.norm(offsets[i]) > eps:
            pole = offsets[i] / np.linalg.norm(offsets[i])  # a zero-length segment continues its parent's
        elif j.parent >= 0:
            pole = poles[j.parent]
        else:
            pole = np.array([0.0, 1.0, 0.0])
        poles[i] = pole
        parent = names[j.parent] if j.parent >= 0 else top
        tip = tuple(rest[i] + j.end_site) if j.end_site is not None else None
        specs.append(
            JointSpec(
                name=names[i],
                parent=parent,
                position=tuple(rest[i]),
                motions=IMPORTED_MOTIONS + ("translation",) * (i in sliding),
                pole=tuple(pole),
                zero=_zero_for(pole),
                axis_child=names[axis] if axis is not None else None,
                tip=tip,
                line=j.line,
            )
        )
    try:
        sk = Skeleton(specs, source=str(path))
    except ValueError as e:
        raise FormatError(path, None, f"cannot build a figure from this hierarchy: {e}") from None
    # boxes that follow the bone lengths in the default figure's proportions
    sk.segment_shapes = body_shapes(sk)

    # joint states: S = Lᵀ · R · L · S0; its first and third columns are all the inverse
    # needs, so only the images of K·x and K·z (K = L · S0, fixed per joint) are rotated
    ours = np.array([sk.index[nm] for nm in names])
    lim = sk.limit_frames[ours]
    k = np.matmul(lim, swing_twist(*np.radians(sk.rest_state[ours]).T))
    # rows vᵀ·L, i.e. Lᵀ·(R·K·e), for the two images of each joint: (F, J, 2, 3)
    local = rotate_by_channels(capture, np.stack([k[:, :, 2], k[:, :, 0]], axis=1), then=lim)
    angles = np.broadcast_to(sk.rest_state, (frames, len(sk), 3)).copy()
    angles[:, ours] = np.degrees(np.stack(swing_twist_from_images(local[:, :, 0], local[:, :, 1]), axis=-1))
    shifts = None
    if sliding:
        shifts = np.zeros((frames, len(sk), 3))
        for i in sliding:
            shifts[:, sk.index[names[i]]] = np.broadcast_to(trans[i], (frames, 3)) - offsets[i]
    film = Film(sk, body, angles, np.ones(frames, bool), fps=frame_rate(capture), figure="embedded", shifts=shifts)
    problem = bounds.film_problem(film)  # e.g. a slide from -1e12 to +1e12: a film cannot hold it
    if problem:
        raise FormatError(path, capture.frames_line, f"read as a film, {problem}")
    if synthetic:
        notes.insert(
            0,
            f"{len(roots)} ROOTs are held by a joint {specs[0].name} added at the origin; "
            f"the body translation is that of ROOT {joints[roots[0]].name}, the others "
            f"move relative to it",
        )
    renamed = [f"{j.name!r} → {nm}" for j, nm in zip(joints, names) if j.name != nm]
    if renamed:
        notes.append(
            "joint names changed to be usable in figure files: "
            + ", ".join(renamed[:10])
            + (f" and {len(renamed) - 10} more" if len(renamed) > 10 else "")
        )
    return BvhImport(film, notes, {nm: j.name for j, nm in zip(joints, names)})


def _unique(name: str, names: list[str]) -> str:
    out, k = name, 2
    while out in names:
        out, k = f"{name}_{k}", k + 1
    return out


def _synthetic_spec(name, names, roots, rest, eps) -> JointSpec:
    lengths = np.linalg.norm(rest[roots], axis=1)
    axis = roots[int(np.argmax(lengths))]
    pole = rest[axis] / lengths.max() if lengths.max() > eps else np.array([0.0, 1.0, 0.0])
    return JointSpec(
        name=name,
        parent=None,
        position=(0.0, 0.0, 0.0),
        motions=IMPORTED_MOTIONS,
        pole=tuple(pole),
        zero=_zero_for(pole),
        axis_child=names[axis] if lengths.max() > eps else None,
    )
