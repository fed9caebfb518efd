"""``aohm interpolate [FILM] --inbetweens N [--mode linear|slerp|spline] -o OUT``.

Keeps FILM's key-frames and sets how to go between them — the inbetween counts, the mode, the
spline's tension, continuity and bias, the ease, stage 2 — and evaluates every inbetween from
them (thesis section 3.2.2; ``aohm.interp.inbetween``). The settings stay in the film: a later
key edit is inbetweened with them. ``--path FILE`` gives Hermite paths for joints (docs/formats.md).
The input film is never changed; the output is written atomically.
"""

from __future__ import annotations

import argparse

from aohm.cli.output import DEFAULT_FIGURE, NOISE, film_or_default, number, plural, print_json, ranges, save_output
from aohm.cli.check import centimetres, height
from aohm.errors import AohmError
from aohm.interp import DEFAULT_MODE, MODES, inbetween, live
from aohm.interp.layers import beneath
from aohm.interp.pins import carry
from aohm.interp.paths import JointPath
from aohm.io.registry import read
from aohm.policy import CONTACT_TOLERANCE, existing


def _counts(text: str):
    """'10' → 10; '4,9,3' → [4, 9, 3]; 'keep' → None (the film's current key times)."""
    if text == "keep":
        return None
    parts = text.split(",")
    try:
        values = [int(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a whole number, a comma-separated list of them (one per gap) or 'keep', not {text!r}"
        )
    return values[0] if len(values) == 1 else values


def _per_key(text: str):
    parts = text.split(",")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number or one number per key-frame, not {text!r}")
    return values[0] if len(values) == 1 else values


def register(sub) -> None:
    p = sub.add_parser(
        "interpolate",
        help="recompute the inbetweens between a film's key-frames",
        description="Keep the key-frames of FILM and compute new inbetweens between them.",
    )
    p.add_argument("film", nargs="?", default=None, help=f"a .film, .bvh or joint.file ({DEFAULT_FIGURE})")
    p.add_argument(
        "--inbetweens",
        "-n",
        type=_counts,
        default=None,
        metavar="N",
        help="inbetweens per gap: one number, one per gap ('4,9,3'), or 'keep' (the "
        "film's current key times; the default)",
    )
    p.add_argument(
        "--mode",
        choices=MODES,
        default=DEFAULT_MODE,
        help="spline (the default: a C1 rotation spline through the keys, auto-clamped "
        "so nothing overshoots a key), slerp (rotations on the shortest arc), or "
        "linear (the thesis's eq. 5 on every joint parameter)",
    )
    p.add_argument("--tension", type=_per_key, default=0.0, metavar="T", help="spline tension, one or one per key")
    p.add_argument("--continuity", type=_per_key, default=0.0, metavar="C", help="spline continuity")
    p.add_argument("--bias", type=_per_key, default=0.0, metavar="B", help="spline bias")
    p.add_argument(
        "--ease",
        type=float,
        nargs=2,
        metavar=("IN", "OUT"),
        default=None,
        help="ease in / ease out in every gap: fractions of the gap spent speeding up "
        "from the first key and slowing into the next",
    )
    p.add_argument("--no-stage2", action="store_true", help="skip stage 2 (held contacts and the floor)")
    p.add_argument(
        "--contact-tolerance",
        type=centimetres,
        default=CONTACT_TOLERANCE,
        metavar="CM",
        help=f"hands and feet this close at both keys of a gap are held still (default {CONTACT_TOLERANCE:g} cm)",
    )
    p.add_argument(
        "--floor",
        type=height,
        default=0.0,
        metavar="Y",
        help="floor height in cm (default 0): feet kept out of it, and on it where the keys stand",
    )
    p.add_argument("--no-floor", action="store_true", help="no floor rule")
    p.add_argument(
        "--no-clamp", action="store_true", help="spline: plain Kochanek–Bartels tangents (may overshoot past a key)"
    )
    p.add_argument(
        "--keep-root-height",
        action="store_true",
        help="where feet are held, never lower the root so the legs reach (the feet slide instead, as reported)",
    )
    p.add_argument(
        "--path",
        action="append",
        default=[],
        metavar="FILE",
        help="joint path file (control points and tangents); may be repeated",
    )
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="where to write the film (.film or .bvh)")
    p.add_argument("--json", action="store_true", help="print the interpolation report as JSON")
    p.set_defaults(func=run)


def run(args) -> int:
    film = film_or_default(args.film)
    paths: dict = {}
    for f in args.path:
        for name, items in read(existing(f), "paths", skeleton=film.skeleton).value.items():
            paths.setdefault(name, []).extend(JointPath(**p.fields()) for p in items)
    if film.joint_keys.any():
        # joints keyed on their own timing: the gaps take the settings, then every frame follows
        if paths or args.keep_root_height or args.tension or args.continuity or args.bias or args.ease:
            raise AohmError(
                "this film has joints keyed on their own timing (aohm info lists them): "
                "interpolate it with --inbetweens, --mode and the stage 2 options only, "
                "or bake it first (aohm bake)"
            )
        out, report = live.interpolate(
            film,
            args.inbetweens,
            args.mode,
            stage2=not args.no_stage2,
            contact=args.contact_tolerance,
            floor=None if args.no_floor else args.floor,
            clamp=not args.no_clamp,
        )
    else:

        def run(f):
            return inbetween(
                f,
                args.inbetweens,
                args.mode,
                tension=args.tension,
                continuity=args.continuity,
                bias=args.bias,
                ease=args.ease,
                stage2=not args.no_stage2,
                paths=paths or None,
                lower_root=not args.keep_root_height,
                plant_tolerance=args.contact_tolerance,
                floor=None if args.no_floor else args.floor,
                clamp=not args.no_clamp,
            )

        # a film with layers: the keys beneath are inbetweened, the layers stay over them
        out, report = beneath(film, run) if film.layers else run(film)
        out = carry(film, out)  # the layers and pins follow the keys, the pins hold again
        if paths or args.keep_root_height:
            # a joint's path and a root kept at its height are not settings a film keeps: the
            # inbetweens they make are baked (kept as made until a key beside them is edited)
            out.baked = ~out.keys
    dropped = save_output(out, args.output)
    if args.json:
        print_json(
            {
                "output": str(args.output),
                "frames": len(out),
                "keys": out.key_numbers,
                "mode": args.mode,
                "dropped": dropped,
                **report.as_dict(),
            }
        )
        return 0
    print(
        f"{args.output}: {plural(len(out), 'frame')}, {plural(len(out.key_numbers), 'key-frame')}, "
        f"{args.mode} inbetweens"
    )
    if report.corrected:
        frames = sorted({f for f, _ in report.corrected})
        print(
            f"  {plural(len(report.corrected), 'inbetween state')} brought back inside joint limits "
            f"(frames {ranges(frames)})"
        )
    lowered = report.root_lowered_cm or [0.0] * len(report.rules)
    for g, (said, slide, drop) in enumerate(zip(report.said, report.foot_slide_cm, lowered)):
        extra = ""
        if report.planted[g] and slide >= NOISE:
            extra += f", off by at most {number(slide)} cm"
        if drop >= 1e-3:  # below a hundredth of a millimetre it is rounding, not news
            extra += f", body lowered up to {number(drop)} cm so the legs reach"
        print(f"  gap {g + 1}: {said}{extra}")
    if report.held_at_limit:
        frames = sorted({f for f, _ in report.held_at_limit})
        joints = sorted({j for _, j in report.held_at_limit})
        print(
            f"  {', '.join(joints)} at a joint limit in frames {ranges(frames)} "
            "(the held limb turns about its contact instead)"
        )
    if report.lifted_frames:
        print(f"  a swing foot lifted out of the floor at frames {ranges(report.lifted_frames)}")
    if report.unreachable_path_frames:
        print(f"  path out of reach at frames {ranges(report.unreachable_path_frames)} (stage 1 kept there)")
    if report.kept_frames:
        print(f"  frames {ranges(report.kept_frames)} lie before the first or after the last key-frame: kept unchanged")
    if dropped:
        print("  not kept in this format: " + "; ".join(dropped))
    return 0
