"""``aohm bake FILM -o OUT``: every frame as a key, for tools that want dense frames.

The film looks exactly as before (every frame is the pose it showed); it just no longer
evaluates anything: each frame is a key of its own. ``aohm reduce`` goes the other way.
"""

from __future__ import annotations

from aohm.cli.output import DEFAULT_FIGURE, film_or_default, plural, print_json, save_output
from aohm.interp.live import bake


def register(sub) -> None:
    p = sub.add_parser(
        "bake",
        help="write every frame as a key (dense frames for other tools)",
        description="Make every frame of FILM a key-frame holding the pose it shows.",
    )
    p.add_argument("film", nargs="?", help=f"a .film or .bvh ({DEFAULT_FIGURE})")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="where to write the film")
    p.add_argument("--json", action="store_true", help="machine-readable summary")
    p.set_defaults(func=run)


def run(args) -> int:
    film = film_or_default(args.film)
    before = len(film.key_numbers)
    out = bake(film)
    dropped = save_output(out, args.output)
    if args.json:
        print_json({"output": str(args.output), "frames": len(out), "keys_before": before, "dropped": dropped})
        return 0
    print(f"{args.output}: {plural(len(out), 'frame')}, every one a key-frame (was {plural(before, 'key-frame')})")
    return 0
