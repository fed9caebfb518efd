"""``aohm check FILM [--json]``: a motion lint of a film's inbetweens (``aohm.interp.check``).

Exit status 0 when nothing is flagged, 1 when something is, 2 for bad input (a file that is not
a film, a negative tolerance, ...).
"""

from __future__ import annotations

import argparse
import math

from aohm.cli.output import DEFAULT_FIGURE, film_label, film_or_default, print_json
from aohm.interp.check import check_film, summary
from aohm.interp.layers import past_limits, past_limits_words
from aohm.interp.pins import PIN_TOLERANCE, misses
from aohm.policy import CONTACT_TOLERANCE


def centimetres(text: str) -> float:
    """A length in cm that is finite and not negative (contact tolerances, margins)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of cm, not {text!r}") from None
    if not math.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"expected a finite number of cm, 0 or more, not {text}")
    return v


def height(text: str) -> float:
    """A floor height in cm: any finite number."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a height in cm, not {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite height in cm, not {text}")
    return v


def register(sub) -> None:
    p = sub.add_parser(
        "check",
        help="motion lint: slides, floor, floating, crossed legs, pops",
        description="Check every gap between key-frames of FILM for what an animator "
        "would not keep: limit violations, sliding contacts, feet under "
        "the floor, floating, crossed legs, drift between identical keys "
        "and angular-speed spikes, and every pin the frames do not hold (frames and distance). "
        "Exit 0 when clean, 1 when flagged.",
    )
    p.add_argument("film", nargs="?", default=None, help=f"a .film, .bvh or joint.file ({DEFAULT_FIGURE})")
    p.add_argument(
        "--tolerance",
        type=centimetres,
        default=CONTACT_TOLERANCE,
        metavar="CM",
        help=f"hands and feet this close at both keys are contacts (default {CONTACT_TOLERANCE:g} cm)",
    )
    p.add_argument("--floor", type=height, default=0.0, metavar="Y", help="floor height in cm (default 0)")
    p.add_argument("--no-floor", action="store_true", help="no floor: skip the floor and floating checks")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def run(args) -> int:
    film = film_or_default(args.film)
    report = check_film(film, tolerance=args.tolerance, floor=None if args.no_floor else args.floor)
    missed = misses(film)  # every pin the frames do not hold: where, and by how much
    pushed = past_limits(film)  # every layer stopped at a joint's limits
    clean = report.clean and not missed and not pushed
    if args.json:
        print_json(
            {
                **report.as_dict(),
                "pins": [{"joint": m.joint, "first": m.first, "last": m.last, "worst_cm": m.worst} for m in missed],
                "layers_past_limits": pushed,
                "clean": clean,
            }
        )
    else:
        print(f"{film_label(args.film)}:")
        for line in summary(report):
            print(f"  {line}")
        holding = [p for p in film.pins or () if not p.release]
        if holding:
            held = len(holding) - len({m.pin for m in missed})
            print(f"  pins: {held} of {len(holding)} held over their frames (within {PIN_TOLERANCE:g} cm)")
        for m in missed:
            print(f"  {m.words()}")
        for r in pushed:
            print(f"  {past_limits_words(r)}")
    return 0 if clean else 1
