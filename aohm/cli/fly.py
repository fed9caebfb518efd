"""``aohm fly FILM -o OUT [--takeoff N --landing M] [--json]``: flights that follow gravity
(``aohm.interp.flight``; docs/body.md).

Between each take-off (the last frame touching the floor) and landing (the next one touching
it) the root is moved so that the centre of mass follows a parabola under g = 9.81 m/s², timed by
the film's frame rate, with constant horizontal speed; rotations stay as they are. A key-frame
inside a flight that disagrees is moved, and said; with ``--keep-keys`` the keys in the air stay
as they are and the flight's time is adjusted to them. The take-off and the landing become keys
and the gaps between them are marked in the air (``flight on`` in the film's gaps), so the
inbetweener keeps the flight ballistic through every later edit. ``--takeoff``/``--landing``
name one flight instead of finding them. A take-off and landing on one frame, or a frame time of 0, is a
one-line error (exit 2).
"""

from __future__ import annotations

from aohm.cli.output import DEFAULT_FIGURE, film_or_default, print_json, save_output
from aohm.interp.flight import fly


def register(sub) -> None:
    p = sub.add_parser(
        "fly",
        help="make the flights of a film follow gravity (a jump's body path)",
        description="Move the root through every flight of FILM (frames off the floor "
        "between a take-off and a landing) so that the centre of mass falls "
        "under gravity with constant horizontal speed.",
    )
    p.add_argument("film", nargs="?", help=f"a .film or .bvh ({DEFAULT_FIGURE})")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="where to write the film")
    p.add_argument("--takeoff", type=int, metavar="N", default=None, help="the take-off frame (1-based)")
    p.add_argument("--landing", type=int, metavar="M", default=None, help="the landing frame (1-based)")
    p.add_argument(
        "--keep-keys",
        action="store_true",
        help="keep the keys in the air where they are and adjust the flight's time to them",
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def run(args) -> int:
    film = film_or_default(args.film)
    out, report = fly(film, args.takeoff, args.landing, keep_keys=args.keep_keys)
    dropped = save_output(out, args.output)
    if args.json:
        print_json(
            {
                "output": str(args.output),
                "flights": [list(f) for f in report.flights],
                "moved_keys": [{"frame": f, "cm": cm} for f, cm in report.moved_keys],
                "retimed": [
                    {"takeoff": t, "landing_was": l, "seconds_before": b, "seconds_after": a}
                    for t, l, b, a in report.retimed
                ],
                "dropped": dropped,
            }
        )
        return 0
    lines = report.lines() or ["no flight: every frame touches the floor, or none after a take-off lands"]
    print(f"{args.output}:")
    for line in lines:
        print(f"  {line}")
    return 0
