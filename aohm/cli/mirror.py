"""``aohm mirror FILM [--frame N | --all] [--side left|right|both] -o OUT``: mirror poses
left ↔ right through the figure's symmetry plane (``aohm.model.mirror``).

``--side both`` (the default) reflects the whole pose, the body's position too; ``--side left``
copies the left side's mirror image onto the right (the left side and the spine stay), ``right``
the other way. Without --frame every frame is mirrored. A figure with no left/right pairs, or a
mirrored state outside a joint's limits, is refused and nothing is written.
"""

from __future__ import annotations

from aohm.cli.output import DEFAULT_FIGURE, film_or_default, print_json, save_output
from aohm.errors import AohmError
from aohm.model.mirror import SIDES, mirror_motion, symmetry_of


def register(sub) -> None:
    p = sub.add_parser("mirror", help="mirror poses left <-> right (the whole pose or one side onto the other)")
    p.add_argument("film", nargs="?", default=None, help=f"a .film, a .bvh or a joint.file ({DEFAULT_FIGURE})")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--frame", type=int, metavar="N", help="mirror only frame N (1-based)")
    where.add_argument("--all", action="store_true", help="mirror every frame (the default)")
    p.add_argument(
        "--side",
        choices=SIDES,
        default="both",
        help="both: reflect the pose; left: the left side's mirror onto the right; right: the reverse",
    )
    p.add_argument("-o", "--output", metavar="OUT", help="where to write the film (.film or .bvh)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def run(args) -> int:
    if not args.output:
        raise AohmError("give -o OUT: where to write the mirrored film")
    film = film_or_default(args.film)
    sk = film.skeleton
    sym = symmetry_of(sk)  # MirrorError for a figure without pairs: exit 2
    if args.frame is not None:
        film.load_frame(args.frame)  # FrameNumberError for a bad number: exit 2
        idx = [args.frame - 1]
    else:
        idx = list(range(len(film)))
    out = film.copy()
    shifts = None if film.shifts is None else film.shifts[idx]
    roots, angles, shifts = mirror_motion(sk, film.roots[idx], film.angles[idx], shifts, args.side)
    out.roots[idx], out.angles[idx] = roots, angles
    if shifts is not None:
        out.shifts[idx] = shifts
    if args.frame is not None:
        # an edited frame is a key (thesis section 3.2.2); the inbetweens beside it follow
        out.save_frame(out.load_frame(args.frame), args.frame, key=True)
    else:
        # every frame mirrored: the baked ones stay as mirrored, the evaluated ones follow the
        # mirrored keys
        out.mark(0, len(out), unbake=False)
    dropped = save_output(out, args.output)
    frames = [i + 1 for i in idx]
    if args.json:
        print_json(
            {
                "output": str(args.output),
                "side": args.side,
                "frames": frames,
                "pairs": [[sk.names[j], sk.names[k]] for j, k in sym.pairs],
                "dropped": dropped,
            }
        )
        return 0
    what = f"frame {frames[0]}" if len(frames) == 1 else f"{len(frames)} frames"
    how = {
        "both": "mirrored",
        "left": "left side mirrored onto the right",
        "right": "right side mirrored onto the left",
    }[args.side]
    print(f"{args.output}: {what} {how} ({len(sym.pairs)} left/right pairs)")
    return 0
