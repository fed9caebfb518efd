"""``aohm reduce [IN] OUT --tolerance CM [--mode M]``: the fewest key-frames the inbetweener needs.

Reads a film or a capture, keeps as few of its frames as key-frames as the search finds such
that the inbetweener (the mode given, the default by default, stage 2 on unless
``--no-stage2``; auto-clamped tangents unless ``--no-clamp``) reproduces every joint and end-effector of every frame within the tolerance
(``aohm.interp.reduce``), and writes the film with the other frames as those inbetweens. Says
how many keys it kept and the worst error. ``--units`` / ``--scale`` bring a capture to cm first,
so the tolerance is in real centimetres. Nothing is written when an argument is bad.
"""

from __future__ import annotations

from aohm.cli.output import DEFAULT_FIGURE, film_label, film_or_default, number, plural, print_json, save_output
from aohm.interp import DEFAULT_MODE, MODES
from aohm.interp.layers import reduce_beneath
from aohm.interp.reduce import check_tolerance, reduce_keys
from aohm.io.registry import kind_of
from aohm.io.units import UNIT_WORDS, check_scale, guess_unit, resolve_scale, scaled_film


def register(sub) -> None:
    p = sub.add_parser(
        "reduce",
        help="fewest key-frames the inbetweener needs to give the film back",
        description="Choose as few key-frames as possible such that the film's own "
        "inbetweener reproduces every frame within the tolerance.",
    )
    p.add_argument(
        "input", nargs="?", default=None, help=f"a .film or .bvh, every frame counts as the truth ({DEFAULT_FIGURE})"
    )
    p.add_argument("output", help="where to write the reduced film (.film or .bvh)")
    p.add_argument(
        "--tolerance",
        "-t",
        required=True,
        metavar="CM",
        help="largest distance (cm) any joint or hand/foot/head end may be from the original",
    )
    p.add_argument(
        "--mode",
        choices=MODES,
        default=DEFAULT_MODE,
        help=f"the inbetweener the keys are chosen for (default {DEFAULT_MODE})",
    )
    p.add_argument(
        "--no-clamp",
        action="store_true",
        help="choose keys for inbetweens with plain Kochanek-Bartels tangents (not auto-clamped; "
        "interpolate --no-clamp makes them again)",
    )
    p.add_argument(
        "--no-stage2", action="store_true", help="choose keys for inbetweens without stage 2 (held contacts, the floor)"
    )
    units = p.add_mutually_exclusive_group()
    units.add_argument(
        "--units",
        choices=("cm", "m", "in", "auto"),
        default=None,
        help="the input's unit (auto: from the figure's height); scaled to cm first",
    )
    units.add_argument("--scale", default=None, metavar="S", help="multiply the input's lengths by S first")
    p.add_argument("--json", action="store_true", help="machine-readable report")
    p.set_defaults(func=run)


def run(args) -> int:
    tol = check_tolerance(args.tolerance)  # bad arguments before anything is read
    if args.scale is not None:
        check_scale(args.scale)
    kind_of(args.output)
    film = film_or_default(args.input)
    s, said = resolve_scale(film, args.scale, args.units)
    if args.scale is None and args.units is None:
        # the tolerance is in the file's own units then: say so when they are not likely cm
        unit, why = guess_unit(film.skeleton.height)
        if unit != "cm":
            said = (
                f"the tolerance is taken in the file's units, which read as {UNIT_WORDS[unit]} "
                f"({why}); give --units auto to reduce in centimetres"
            )
    film = scaled_film(film, s)
    # a film with layers: the keys beneath are reduced, the layers stay over them
    result = reduce_beneath(
        film, lambda f: reduce_keys(f, tol, args.mode, stage2=not args.no_stage2, clamp=not args.no_clamp)
    )
    dropped = save_output(result.film, args.output)
    report = {
        "input": film_label(args.input),
        "output": str(args.output),
        "scale": s,
        "units": said,
        "stage2": not args.no_stage2,
        "clamp": not args.no_clamp,
        "dropped": dropped,
        **result.as_dict(),
        "key_frames": result.film.key_numbers,
    }
    if args.json:
        print_json(report)
        return 0
    n = len(result.film)
    share = 100.0 * result.kept / n if n else 0.0
    print(
        f"{args.output}: {plural(result.kept, 'key-frame')} kept of {plural(n, 'frame')} "
        f"({number(share)} %), {args.mode} inbetweens{'' if not args.no_stage2 else ' without stage 2'}"
        f"{'' if not args.no_clamp else ', tangents not clamped'}; "
        f"worst error {number(result.worst_cm)} cm at frame {result.worst_frame} "
        f"(tolerance {number(tol)} cm)"
    )
    if said:
        print(f"  {said}")
    if dropped:
        print("  not kept in this format: " + "; ".join(dropped))
    return 0
