"""Inbetweening (thesis section 3.2.2 and 3.2.3; docs/design.md section 3, "Interpolation").

``inbetween(film, n)`` keeps a film's key-frames and recomputes every inbetween:

1. stage 1 — each joint and the root between consecutive keys: the C1 rotation spline with
   auto-clamped tangents (the default), slerp on the shortest arcs, or eq. 5 on every
   parameter (the thesis, ``linear``); equal keys hold; optional ease in / out per gap; each
   key's tangent type (``aohm.model.gaps.TANGENTS``: auto, free, flat shape its tangents;
   a linear key's gap is eq. 5, a stepped key's gap holds it, through steps 2 and 3 too);
2. joint limits — inbetween states outside a limit are brought back to the nearest point of
   the limit patch, and reported;
3. stage 2 — hands and feet within 1 cm at both keys are held: one by translating the body
   (the thesis), several by limb reach, the root lowered where the legs would not reach; the
   feet kept out of the floor, and on it where the keys stand (``aohm.interp.stage_two``);
4. algorithmic paths — a joint the animator gave a Hermite path (eqs. 7–13) follows it, the
   rest of its limb solved by reach.

The old inbetweens are replaced; a frame the animator edited and saved is a key-frame
(``Film.save_frame`` marks it so) and is kept like any other key. Frames before the first
key-frame or after the last are between no two keys: they are kept unchanged (and reported).
"""

from aohm.interp.pipeline import (
    DEFAULT_MODE,
    MODES,
    InterpolationError,
    InterpolationReport,
    JointPath,
    inbetween,
    interpolate_shifts,
    interpolate_states,
)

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
