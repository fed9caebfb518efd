"""How a film goes from one key to the next: the settings the inbetweener reads (thesis
section 3.2.2, INTER-POL; Appendix B) and that a live film keeps beside its keys.

A film's keys are the animation; every other frame is evaluated from them with these settings,
so the settings are part of the film, not arguments of one INTER-POL. They live where an
animator sets them:

- per key: the Kochanek–Bartels tension, continuity and bias of the spline through it, and
  its tangent type (:data:`TANGENTS`);
- per gap (stored at the key that starts it): the mode (spline, slerp or linear: eq. 5) and the
  ease in and out, as fractions of the gap;
- per film (:class:`Inbetweening`): whether stage 2 runs (section 3.2.3: planted feet, the
  floor), its contact tolerance, the floor's height and whether the spline is auto-clamped.

The inbetween timing is the keys' spacing itself: a gap of n inbetweens is n frames between
two keys.
"""

from __future__ import annotations

from dataclasses import dataclass

from aohm.policy import CONTACT_TOLERANCE

#: The inbetween modes, in the order their codes are stored (``Film.mode`` holds the index).
MODES = ("linear", "slerp", "spline")
#: The default: the C1 rotation spline with auto-clamped tangents; "linear" is eq. 5.
DEFAULT_MODE = "spline"
#: A key's tangent type, in the order their codes are stored (``Film.tangent`` holds the index),
#: as a curve editor names them: "auto" the spline's own tangent, auto-clamped when the film's
#: ``clamp`` is on (the default: no overshoot past a key); "free" the Kochanek–Bartels tangent
#: of the key's tension, continuity and bias, never clamped (its handles are those three);
#: "flat" a zero tangent (the curve stops at the key); "linear" the gap the key starts is
#: thesis eq. 5; "stepped" the gap the key starts holds the key's value until the next key.
TANGENTS = ("auto", "linear", "flat", "free", "stepped")
DEFAULT_TANGENT = "auto"
#: The version of the inbetweener's results. A film file names the version that evaluated its
#: inbetweens (``inbetweener N``); when the inbetweener changes what it makes, this goes up, and
#: a film evaluated by another version opens with those inbetweens kept as they were saved
#: (baked) instead of contradicting its keys. Raise it with any change to stage 1 or stage 2.
INBETWEENER = 1


@dataclass(frozen=True)
class Inbetweening:
    """The film-wide settings of the inbetweener."""

    stage2: bool = True
    contact: float = CONTACT_TOLERANCE  # cm
    floor: float | None = 0.0  # cm; None: no floor rule
    clamp: bool = True  # auto-clamped spline tangents (no overshoot)


DEFAULT_INBETWEENING = Inbetweening()
