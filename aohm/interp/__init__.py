"""Inbetweening (thesis section 3.2.2 and 3.2.3; DESIGN.md section 3, "Interpolation").

``inbetween(film, n)`` keeps a film's key-frames and recomputes every inbetween:

1. stage 1 — each parameter of each joint and the root translation between consecutive keys
   (eq. 5): linear (the thesis, the default), slerp of the swing-twist rotations, or
   Kochanek–Bartels splines through the keys; optional ease in / out per gap;
2. joint limits — inbetween states outside a limit are brought back to the nearest point of
   the limit patch, and reported;
3. stage 2 — a single planted end-effector is held still by translating the body; both feet
   planted are held by leg reach, the root lowered where the legs would not reach (beyond the
   thesis; the legs found by structure, so any figure); otherwise the root moves linearly (eq. 6);
4. algorithmic paths — a joint the animator gave a Hermite path (eqs. 7–13) follows it, the
   rest of its limb solved by reach.

The old inbetweens are replaced; a frame the animator edited and saved is a key-frame
(``Film.save_frame`` marks it so) and is kept like any other key. Frames before the first
key-frame or after the last are between no two keys: they are kept unchanged (and reported).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from aohm.kinematics.reach import limb_of
from aohm.interp.angles import rewrap, unwrap_keys
from aohm.interp.ease import ease_table, eased
from aohm.interp.limits import bring_inside
from aohm.interp.linear import lerp_keys
from aohm.interp.paths import JointPath, follow_paths, paths_by_gap
from aohm.interp.planted import PLANT_TOLERANCE, plant
from aohm.interp.slerp import slerp_keys
from aohm.interp.splines import per_key, spline_keys
from aohm.interp.timing import (InterpolationError, Timing, current_counts, gap_counts,
                                layout)
from aohm.model.film import Film
from aohm.model.pose import wrapped_dofs

MODES = ("linear", "slerp", "spline")

__all__ = ["inbetween", "InterpolationReport", "InterpolationError", "JointPath", "MODES"]


@dataclass
class InterpolationReport:
    """What inbetweening did beyond plain interpolation. Frame numbers are 1-based, in the new film.

    corrected:  (frame, joint) states that left a joint limit and were brought back inside;
    planted:    per gap, the end-effectors stage 2 held still (() when none);
    rules:      per gap, which stage 2 rule ran: "one effector", "both feet", "root", "still";
    foot_slide_cm: per gap, the largest distance a planted foot still slides (both-feet rule);
    root_lowered_cm: per gap, the most the root was lowered so both legs reach their planted
        feet (both-feet rule; 0 where the legs reached anyway);
    lowered_frames: the frames whose root was lowered;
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

    @property
    def max_foot_slide_cm(self) -> float:
        return max(self.foot_slide_cm, default=0.0)

    def as_dict(self) -> dict:
        return {"corrected": [{"frame": f, "joint": j} for f, j in self.corrected],
                "planted": [list(p) for p in self.planted], "rules": list(self.rules),
                "foot_slide_cm": list(self.foot_slide_cm),
                "unreachable_path_frames": list(self.unreachable_path_frames),
                "root_lowered_cm": list(self.root_lowered_cm),
                "lowered_frames": list(self.lowered_frames), "kept_frames": list(self.kept_frames)}


def interpolate_states(film: Film, timing: Timing, mode: str, u: np.ndarray, tension, continuity,
                       bias) -> tuple[np.ndarray, np.ndarray]:
    """Stage 1 in the chosen mode: (roots (F, 3), angles (F, J, 3)), keys exactly as given."""
    sk = film.skeleton
    idx = np.flatnonzero(film.keys)
    key_roots, key_angles = film.roots[idx], film.angles[idx]
    wrapped = wrapped_dofs(sk)
    unwrapped = unwrap_keys(key_angles, wrapped)
    gap = timing.gap
    if mode == "spline":
        frames = timing.counts + 1
        angles = spline_keys(unwrapped, gap, u, frames, tension, continuity, bias)
        roots = spline_keys(key_roots, gap, u, frames, tension, continuity, bias)
    else:
        angles = lerp_keys(unwrapped, gap, u)
        roots = lerp_keys(key_roots, gap, u)
        if mode == "slerp":
            angles = slerp_keys(key_angles, gap, u, angles, sk.free[:, 1])
    angles = rewrap(angles, unwrapped, key_angles, gap)
    angles[timing.key_frames] = key_angles
    roots[timing.key_frames] = key_roots
    return roots, angles


def inbetween(film: Film, inbetweens=None, mode: str = "linear", *, tension=0.0, continuity=0.0,
              bias=0.0, ease=None, stage2: bool = True, paths: dict | None = None,
              plant_tolerance: float = PLANT_TOLERANCE,
              lower_root: bool = True) -> tuple[Film, InterpolationReport]:
    """A new film: the key-frames of ``film`` with freshly computed inbetweens between them.

    inbetweens: one whole number for every gap, one per gap, or None to keep the film's
        current key times (the number of frames now between its keys).
    mode: "linear" (thesis eq. 5), "slerp" or "spline" (Kochanek–Bartels; tension, continuity
        and bias one number or one per key-frame, each in [-1, 1]; all 0 is Catmull-Rom).
    ease: None, one (ease_in, ease_out) pair for all gaps, or one per gap (fractions of the gap).
    stage2: apply the planted-effector heuristics; lower_root: let the both-feet rule lower the
        root where the legs cannot reach the planted feet. paths: {joint: JointPath or [JointPath]}.
    The input film is not changed. Raises InterpolationError (an AohmError) for bad arguments.
    """
    if mode not in MODES:
        raise InterpolationError(f"unknown interpolation mode {mode!r}; expected one of {', '.join(MODES)}")
    sk = film.skeleton
    n_keys = int(np.count_nonzero(film.keys))
    counts = gap_counts(current_counts(film.keys) if inbetweens is None and n_keys >= 2 else
                        (0 if inbetweens is None else inbetweens), n_keys)
    key_numbers = film.key_numbers
    t, c, b = (per_key(v, n_keys, name) for v, name in
               ((tension, "tension"), (continuity, "continuity"), (bias, "bias")))
    ease_pairs = ease_table(ease, n_keys - 1)
    gap_paths = paths_by_gap(paths, sk, key_numbers)
    for _, jp in gap_paths:
        if limb_of(sk, jp.joint) is None:
            raise InterpolationError(f"path for {jp.joint}: a path needs the end joint of a "
                                     "two-segment limb (a wrist or an ankle)")
    if not (np.isfinite(plant_tolerance) and plant_tolerance >= 0):
        raise InterpolationError("plant tolerance must be a non-negative number of cm")

    timing = layout(counts)
    u = timing.u if ease_pairs is None else eased(timing.u, ease_pairs[timing.gap, 0], ease_pairs[timing.gap, 1])
    roots, angles = interpolate_states(film, timing, mode, u, t, c, b)
    timing = Timing(timing.counts, timing.gap, u, timing.key_frames)
    report = InterpolationReport()

    inb = ~timing.is_key
    idx = np.flatnonzero(film.keys)
    nearer = np.where(u < 0.5, timing.gap, timing.gap + 1)
    sub = angles[inb]
    corrected = bring_inside(sk, sub, film.angles[idx][nearer[inb]])
    angles[inb] = sub
    rows, joints = np.nonzero(corrected)
    frame_numbers = np.flatnonzero(inb)[rows] + 1
    report.corrected = [(int(f), sk.names[j]) for f, j in zip(frame_numbers, joints)]

    g = len(timing.counts)
    if stage2:
        two = plant(sk, timing, roots, angles, plant_tolerance, inb, lower_root)
        report.planted, report.rules = two.planted, two.rule
        report.foot_slide_cm = [float(x) for x in two.foot_slide_cm]
        report.root_lowered_cm = [float(x) for x in two.root_lowered_cm]
        report.lowered_frames = [f + 1 for f in two.lowered_frames]
        if two.corrected:
            done = set(report.corrected)
            extra = {(f + 1, sk.names[j]) for f, j in two.corrected} - done
            report.corrected = sorted(done | extra)
    else:
        report.planted, report.rules, report.foot_slide_cm = [()] * g, ["off"] * g, [0.0] * g
        report.root_lowered_cm = [0.0] * g

    if gap_paths:
        missed = follow_paths(sk, timing, roots, angles, gap_paths, inb)
        report.unreachable_path_frames = [f + 1 for f in missed]

    return _with_outer_frames(film, roots, angles, timing.is_key, report)


def _with_outer_frames(film: Film, roots, angles, keys, report: InterpolationReport):
    """The new film with the old one's frames before its first / after its last key-frame put
    back unchanged, and the report's frame numbers moved to match."""
    at = np.flatnonzero(film.keys)
    lead, tail = int(at[0]), int(at[-1]) + 1
    if lead or tail < len(film):
        roots = np.concatenate([film.roots[:lead], roots, film.roots[tail:]])
        angles = np.concatenate([film.angles[:lead], angles, film.angles[tail:]])
        keys = np.concatenate([film.keys[:lead], keys, film.keys[tail:]])
        report.corrected = [(f + lead, j) for f, j in report.corrected]
        report.unreachable_path_frames = [f + lead for f in report.unreachable_path_frames]
        report.lowered_frames = [f + lead for f in report.lowered_frames]
        inner = len(keys) - lead - (len(film) - tail)
        report.kept_frames = list(range(1, lead + 1)) + list(range(lead + inner + 1, len(keys) + 1))
    out = Film(film.skeleton, roots, angles, keys, fps=film.fps, figure=film.figure)
    return out, report
