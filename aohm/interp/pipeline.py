"""The inbetween pipeline (thesis sections 3.2.2 and 3.2.3): ``inbetween(film, n)`` — stage 1,
the joint-limit correction, stage 2, algorithmic paths — and its report. The package's
docstring (``aohm.interp``) says what each step does; this module is where they run in order.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.kinematics.reach import limb_of
from aohm.interp.angles import rewrap, unwrap_keys
from aohm.interp.ease import ease_table, eased
from aohm.interp.finite import check_keys, check_result
from aohm.interp.flight import ballistic
from aohm.interp.limits import bring_inside
from aohm.interp.linear import lerp_keys
from aohm.interp.paths import JointPath, follow_paths, paths_by_gap
from aohm.interp.stage_two import plant
from aohm.interp.rotations import hold_equal, hold_equal_keys, rotation_stage1
from aohm.interp.splines import CLAMPED, FLAT, gap_overrides, key_shapes, per_key, spline_keys
from aohm.interp.timing import InterpolationError, Timing, current_counts, gap_counts, layout
from aohm.model.film import Film
from aohm.model.limit_table import limit_table
from aohm.model.gaps import DEFAULT_MODE, MODES, Inbetweening  # the modes' one home: a film keeps them
from aohm.model.pose import limit_mask, wrapped_dofs
from aohm.policy import CONTACT_TOLERANCE

__all__ = [
    "inbetween",
    "InterpolationReport",
    "InterpolationError",
    "JointPath",
    "MODES",
    "DEFAULT_MODE",
    "interpolate_states",
    "interpolate_shifts",
]


@dataclass
class InterpolationReport:
    """What inbetweening did beyond plain interpolation. Frame numbers are 1-based, in the new film.

    corrected:  (frame, joint) stage 1 states that left a joint limit and were brought back inside;
    held_at_limit: (frame, joint) states of limbs stage 2 solved that stopped at a joint limit
        (an ankle that cannot bend further: the foot turns about its contact instead);
    planted:    per gap, the contacts stage 2 held still ("left foot", ...; () when none);
    rules:      per gap, which stage 2 rule ran: "contacts", "grounded",
        "raised", "root", "still", "off";
    said:       per gap, the same in the animator's words ("both feet held", ...);
    foot_slide_cm: per gap, the largest distance a held contact is off its line between keys;
    root_lowered_cm: per gap, the most the root was lowered so the legs reach their held feet
        (0 where the legs reached anyway);
    lowered_frames: the frames whose root was lowered;
    lifted_frames: frames where a swing foot was lifted out of the floor by its leg;
    grounded_frames: frames where the body was moved vertically to keep a foot on the floor;
    unreachable_path_frames: frames whose path point was out of reach (stage 1/2 kept there);
    kept_frames: frames before the first or after the last key-frame, kept unchanged (nothing
        to interpolate there).
    """

    corrected: list[tuple[int, str]] = field(default_factory=list)
    planted: list[tuple[str, ...]] = field(default_factory=list)
    rules: list[str] = field(default_factory=list)
    foot_slide_cm: list[float] = field(default_factory=list)
    unreachable_path_frames: list[int] = field(default_factory=list)
    root_lowered_cm: list[float] = field(default_factory=list)
    lowered_frames: list[int] = field(default_factory=list)
    kept_frames: list[int] = field(default_factory=list)
    said: list[str] = field(default_factory=list)
    held_at_limit: list[tuple[int, str]] = field(default_factory=list)
    lifted_frames: list[int] = field(default_factory=list)
    grounded_frames: list[int] = field(default_factory=list)

    @property
    def max_foot_slide_cm(self) -> float:
        return max(self.foot_slide_cm, default=0.0)

    def as_dict(self) -> dict:
        return {
            "corrected": [{"frame": f, "joint": j} for f, j in self.corrected],
            "planted": [list(p) for p in self.planted],
            "rules": list(self.rules),
            "foot_slide_cm": list(self.foot_slide_cm),
            "unreachable_path_frames": list(self.unreachable_path_frames),
            "root_lowered_cm": list(self.root_lowered_cm),
            "lowered_frames": list(self.lowered_frames),
            "kept_frames": list(self.kept_frames),
            "said": list(self.said),
            "held_at_limit": [{"frame": f, "joint": j} for f, j in self.held_at_limit],
            "lifted_frames": list(self.lifted_frames),
            "grounded_frames": list(self.grounded_frames),
        }


def interpolate_states(
    film: Film,
    timing: Timing,
    mode: str,
    u: np.ndarray,
    tension,
    continuity,
    bias,
    clamp: bool = True,
    inside: np.ndarray | None = None,
    joints: np.ndarray | None = None,
    tangent=None,
) -> tuple[np.ndarray, np.ndarray]:
    """Stage 1 in the chosen mode: (roots (F, 3), angles (F, J, 3)), keys exactly as given.

    linear: eq. 5 on every parameter and the root; slerp: rotations on the shortest arc
    (``aohm.interp.rotations``), the root linear; spline: the C1 rotation spline, numbers (the
    root, flexion angles, twists) on Kochanek–Bartels splines, auto-clamped unless ``clamp`` is
    off. In every mode a joint equal at both keys of a gap holds still there. ``inside`` (F, J)
    bool, when given, is set True where a state is already known to be inside its limits (the
    rerouting of limited swings tests them), so the correction after stage 1 need not again.

    ``joints`` (indices), when given: only those joints' states are made — angles (F, len, 3)
    and ``inside`` (F, len) for them, the same numbers as their columns of the whole result (each
    joint's stage 1 is its own: a slider on one joint pays for that joint alone).
    ``tangent``: each key's tangent type (codes into ``aohm.model.gaps.TANGENTS``) or None (all
    "auto"): a free or flat key shapes the splines' tangents, a linear key's gap is eq. 5 and a
    stepped key's gap holds the key (``aohm.interp.splines``)."""
    sk = film.skeleton
    idx = np.flatnonzero(film.keys)
    clamp = key_shapes(tangent, clamp, len(idx))
    key_roots, key_angles = film.roots[idx], film.angles[idx]
    wrapped = wrapped_dofs(sk)
    if joints is not None:
        key_angles, wrapped = key_angles[:, joints], wrapped[joints]
    unwrapped = unwrap_keys(key_angles, wrapped)
    gap = timing.gap
    frames = timing.counts + 1
    if mode == "spline" and len(idx) >= 2:
        numbers = spline_keys(unwrapped, gap, u, frames, tension, continuity, bias, clamp)
        roots = spline_keys(key_roots, gap, u, frames, tension, continuity, bias, clamp)
    else:
        numbers = lerp_keys(unwrapped, gap, u)
        roots = lerp_keys(key_roots, gap, u)
    angles = (
        numbers
        if mode == "linear"
        else rotation_stage1(
            sk, key_angles, numbers, gap, u, mode, frames, tension, continuity, bias, clamp, inside, joints
        )
    )
    linear, stepped = gap_overrides(tangent, len(idx) - 1)
    if linear is not None:
        _override_gaps(linear, stepped, gap, u, unwrapped, angles)
        _override_gaps(linear, stepped, gap, u, key_roots, roots)
        if inside is not None:  # what the rotation stage tested is no longer these states
            inside[linear[gap] | stepped[gap]] = False
    angles = rewrap(angles, unwrapped, key_angles, gap)
    hold_equal_keys(key_angles, key_roots, gap, angles, roots)
    if inside is not None and len(idx) >= 2:
        # flat tangents never leave the keys' interval either (a monotone cubic); free ones may
        if mode == "linear" or (np.isin(clamp, (CLAMPED, FLAT)).all() if np.ndim(clamp) else clamp):
            inside |= _between_inside_keys(sk, key_angles, mode, joints)[gap]
        # a held key's state is as inside as the key is
        inside &= ~np.all(key_angles[:-1] == key_angles[1:], axis=-1)[gap]
    angles[timing.key_frames] = key_angles
    roots[timing.key_frames] = key_roots
    return roots, angles


def _override_gaps(linear, stepped, gap, u, key_values, values) -> None:
    """In place: the frames of gaps whose first key is "linear" take eq. 5 (``lerp_keys``),
    those of "stepped" gaps the first key's values."""
    rows = np.flatnonzero(linear[gap])
    if len(rows):
        values[rows] = lerp_keys(key_values, gap[rows], u[rows])
    rows = np.flatnonzero(stepped[gap])
    if len(rows):
        values[rows] = key_values[gap[rows]]


def interpolate_shifts(
    film: Film, timing: Timing, mode: str, u: np.ndarray, tension, continuity, bias, clamp: bool = True, tangent=None
) -> np.ndarray | None:
    """Stage 1 for the translating joints' shifts (F, J, 3), or None when the film has none.

    A shift is a position like the root's and is interpolated as the root is: eq. 5 in the
    linear and slerp modes, the Kochanek–Bartels spline in the spline mode; a joint whose shift
    is equal at both keys of a gap holds it exactly."""
    if film.shifts is None:
        return None
    sk = film.skeleton
    idx = np.flatnonzero(film.keys)
    moving = np.flatnonzero(sk.translating)
    out = np.zeros((timing.frames, len(sk), 3))
    keys = film.shifts[idx][:, moving]  # (K, M, 3)
    if len(idx) >= 2:
        if mode == "spline":
            vals = spline_keys(
                keys, timing.gap, u, timing.counts + 1, tension, continuity, bias, key_shapes(tangent, clamp, len(idx))
            )
        else:
            vals = lerp_keys(keys, timing.gap, u)
        linear, stepped = gap_overrides(tangent, len(idx) - 1)
        if linear is not None:
            _override_gaps(linear, stepped, timing.gap, u, keys, vals)
        hold_equal(keys, timing.gap, vals)
        out[:, moving] = vals
    out[timing.key_frames] = film.shifts[idx]
    return out


def _between_inside_keys(sk, key_angles: np.ndarray, mode: str, joints=None) -> np.ndarray:
    """(G, J) bool: joints whose inbetweens in a gap are inside their limits because both keys
    are — a joint with plain [min, max] ranges only (no polygon, no wedge around the circle),
    interpolated as numbers: eq. 5 and the clamped spline never leave the keys' interval. (In
    the rotation modes a spherical joint's θ, φ come from its swing, so only joints without φ
    qualify there.) Joints without any limit qualify always. ``joints``: key_angles holds only
    those joints' columns."""
    plain, unlimited = _plain_joints(sk)
    if mode != "linear":
        plain = plain & ~sk.free[:, 1]
    if joints is None:
        ok = limit_mask(sk, key_angles)  # (K, J)
    else:
        plain, unlimited = plain[joints], unlimited[joints]
        ok = limit_table(sk).inside(key_angles, joints)
    return (plain & ok[:-1] & ok[1:]) | unlimited


def _plain_joints(sk) -> tuple[np.ndarray, np.ndarray]:
    """(plain (J,), unlimited (J,)): joints with plain [min, max] ranges only, and joints with
    no limit at all, free in every degree of freedom (``_between_inside_keys``)."""
    plain = np.array(
        [lim.polygon is None and all(r is None or not r.periodic for r in lim.ranges) for lim in sk.limits], bool
    )
    unlimited = np.array([lim.polygon is None and all(r is None for r in lim.ranges) for lim in sk.limits], bool)
    return plain, unlimited & sk.free.all(axis=1)


def inbetween(
    film: Film,
    inbetweens=None,
    mode: str = DEFAULT_MODE,
    *,
    tension=0.0,
    continuity=0.0,
    bias=0.0,
    ease=None,
    stage2: bool = True,
    paths: dict | None = None,
    plant_tolerance: float = CONTACT_TOLERANCE,
    lower_root: bool = True,
    floor: float | None = 0.0,
    clamp: bool = True,
    joints_of_their_own=None,
    wanted=None,
    tangent=None,
    released=None,
) -> tuple[Film, InterpolationReport]:
    """A new film: the key-frames of ``film`` with freshly computed inbetweens between them.

    inbetweens: one whole number for every gap, one per gap, or None to keep the film's
        current key times (the number of frames now between its keys).
    mode: "spline" (the default: the C1 rotation spline, Kochanek–Bartels tangents — tension,
        continuity and bias one number or one per key-frame, each in [-1, 1]; all 0 is
        Catmull-Rom — auto-clamped unless ``clamp`` is off), "slerp" (shortest arcs) or
        "linear" (thesis eq. 5).
    ease: None, one (ease_in, ease_out) pair for all gaps, or one per gap (fractions of the gap).
    stage2: hold contacts and keep the floor; plant_tolerance: hands and feet within this many
        cm at both keys of a gap are held; lower_root: let stage 2 lower the root where the legs
        cannot reach their held feet; floor: the floor's height (cm; None: no floor rule).
        paths: {joint: JointPath or [JointPath]}.
    tangent: None (every key "auto") or one tangent type per key-frame (codes into
        ``aohm.model.gaps.TANGENTS``): auto, linear (the gap the key starts is eq. 5), flat,
        free or stepped (the gap the key starts holds the key's values).
    joints_of_their_own: None, or ``f(timing, roots, angles, shifts, known)`` that replaces, after
        stage 1, the states of the joints keyed on their own timing (``aohm.interp.live``), so the
        joint-limit correction and stage 2 see them as they are.
    released: None, or (gaps, contacts) bool: contacts stage 2 does not hold in a gap (the
        animator released them: ``aohm.interp.pins.released``).
    The input film is not changed. Raises InterpolationError (an AohmError) for bad arguments.
    """
    if mode not in MODES:
        raise InterpolationError(f"unknown interpolation mode {mode!r}; expected one of {', '.join(MODES)}")
    check_keys(film)  # no key beyond the one limit: nothing overflows (interp/finite.py)
    sk = film.skeleton
    n_keys = int(np.count_nonzero(film.keys))
    counts = gap_counts(
        current_counts(film.keys) if inbetweens is None and n_keys >= 2 else (0 if inbetweens is None else inbetweens),
        n_keys,
    )
    key_numbers = film.key_numbers
    t, c, b = (
        per_key(v, n_keys, name) for v, name in ((tension, "tension"), (continuity, "continuity"), (bias, "bias"))
    )
    ease_pairs = ease_table(ease, n_keys - 1)
    gap_paths = paths_by_gap(paths, sk, key_numbers)
    for _, jp in gap_paths:
        limb = limb_of(sk, jp.joint)
        if limb is None:
            raise InterpolationError(
                f"path for {jp.joint}: a path needs the end joint of a two-segment limb (a wrist or an ankle)"
            )
        chain = [*limb.ancestors, limb.upper, limb.middle, limb.end]
        if film.shifts is not None and np.any(film.shifts[:, chain]):
            # the path's limb is solved by the analytic reach, which takes offsets as fixed
            raise InterpolationError(
                f"path for {jp.joint}: a joint of its limb's chain slides "
                "in this film (position channels); paths need fixed segments"
            )
    if not (np.isfinite(plant_tolerance) and plant_tolerance >= 0):
        raise InterpolationError(f"contact tolerance must be a finite number of cm, 0 or more, not {plant_tolerance}")
    if floor is not None and not np.isfinite(floor):
        raise InterpolationError(f"floor height must be a finite number of cm, not {floor}")

    timing = layout(counts, len(sk))
    u = timing.u if ease_pairs is None else eased(timing.u, ease_pairs[timing.gap, 0], ease_pairs[timing.gap, 1])
    known = np.zeros((timing.frames, len(sk)), bool)
    if tangent is not None:
        key_shapes(tangent, clamp, n_keys)  # InterpolationError for a bad one, before any work
    roots, angles = interpolate_states(film, timing, mode, u, t, c, b, clamp, known, tangent=tangent)
    shifts = interpolate_shifts(film, timing, mode, u, t, c, b, clamp, tangent)
    if joints_of_their_own is not None:
        joints_of_their_own(timing, roots, angles, shifts, known)
    timing = Timing(timing.counts, timing.gap, u, timing.key_frames)
    report = InterpolationReport()
    # a stepped key's gap holds stage 1's values: the limit correction and stage 2 leave it be
    _, stepped = gap_overrides(tangent, n_keys - 1)
    held = None if stepped is None else np.flatnonzero(stepped[timing.gap] & ~timing.is_key)
    if held is not None and len(held):
        kept = (roots[held].copy(), angles[held].copy(), None if shifts is None else shifts[held].copy())

    inb = ~timing.is_key if wanted is None else ~timing.is_key & np.asarray(wanted, bool)[timing.gap]
    idx = np.flatnonzero(film.keys)
    nearer = np.where(u < 0.5, timing.gap, timing.gap + 1)
    sub = angles[inb]
    corrected = bring_inside(sk, sub, film.angles[idx][nearer[inb]], known[inb])
    angles[inb] = sub
    rows, joints = np.nonzero(corrected)
    frame_numbers = np.flatnonzero(inb)[rows] + 1
    report.corrected = [(int(f), sk.names[j]) for f, j in zip(frame_numbers, joints)]

    g = len(timing.counts)
    if stage2:
        two = plant(sk, timing, roots, angles, plant_tolerance, inb, lower_root, floor, shifts, released)
        report.planted, report.rules = two.planted, two.rule
        report.said = [two.words(i) for i in range(g)]
        report.lifted_frames = [f + 1 for f in two.lifted_frames]
        report.grounded_frames = [f + 1 for f in two.grounded_frames]
        report.foot_slide_cm = [float(x) for x in two.foot_slide_cm]
        report.root_lowered_cm = [float(x) for x in two.root_lowered_cm] if two.root_lowered_cm is not None else []
        report.lowered_frames = [f + 1 for f in two.lowered_frames]
        report.held_at_limit = sorted({(f + 1, sk.names[j]) for f, j in two.corrected})
    else:
        report.planted, report.rules, report.foot_slide_cm = [()] * g, ["off"] * g, [0.0] * g
        report.said = ["stage 2 off"] * g
        report.root_lowered_cm = [0.0] * g

    if gap_paths:
        missed = follow_paths(sk, timing, roots, angles, gap_paths, inb)
        report.unreachable_path_frames = [f + 1 for f in missed]

    if held is not None and len(held):
        roots[held], angles[held] = kept[0], kept[1]
        if shifts is not None:
            shifts[held] = kept[2]

    out, report = _with_outer_frames(film, roots, angles, timing.is_key, report, shifts)
    check_result(out)  # nor an inbetween a spline carried past it
    # the result carries the settings it was made with, so evaluating its keys gives it again
    at = np.flatnonzero(out.keys)
    out.tcb[at] = np.stack([t, c, b], axis=1)
    if ease_pairs is not None:
        out.ease[at[:-1]] = ease_pairs
    out.mode[at[:-1]] = MODES.index(mode)
    if tangent is not None:
        out.tangent[at] = np.asarray(tangent, np.int8).reshape(-1)
    out.inbetweening = Inbetweening(stage2=stage2, contact=float(plant_tolerance), floor=floor, clamp=clamp)
    if film.flight[idx].any():  # the gaps in the air keep their mark and follow gravity
        out.flight[at] = film.flight[idx]
        ballistic(out, 0, out.roots, out.angles, out.shifts)
    return out, report


def _with_outer_frames(film: Film, roots, angles, keys, report: InterpolationReport, shifts=None):
    """The new film with the old one's frames before its first / after its last key-frame put
    back unchanged, and the report's frame numbers moved to match."""
    at = np.flatnonzero(film.keys)
    lead, tail = int(at[0]), int(at[-1]) + 1
    if lead or tail < len(film):
        roots = np.concatenate([film.roots[:lead], roots, film.roots[tail:]])
        angles = np.concatenate([film.angles[:lead], angles, film.angles[tail:]])
        keys = np.concatenate([film.keys[:lead], keys, film.keys[tail:]])
        if shifts is not None and film.shifts is not None:
            shifts = np.concatenate([film.shifts[:lead], shifts, film.shifts[tail:]])
        report.corrected = [(f + lead, j) for f, j in report.corrected]
        report.held_at_limit = [(f + lead, j) for f, j in report.held_at_limit]
        report.unreachable_path_frames = [f + lead for f in report.unreachable_path_frames]
        report.lowered_frames = [f + lead for f in report.lowered_frames]
        report.lifted_frames = [f + lead for f in report.lifted_frames]
        report.grounded_frames = [f + lead for f in report.grounded_frames]
        inner = len(keys) - lead - (len(film) - tail)
        report.kept_frames = list(range(1, lead + 1)) + list(range(lead + inner + 1, len(keys) + 1))
    made = np.ones(len(keys), bool)  # the frames made here are evaluated, not baked
    made[:lead] = made[len(keys) - (len(film) - tail) :] = False
    baked = np.zeros(len(keys), bool)
    baked[~made] = np.concatenate([film.baked[:lead], film.baked[tail:]])
    out = Film(film.skeleton, roots, angles, keys, fps=film.fps, figure=film.figure, shifts=shifts, baked=baked)
    return out, report
