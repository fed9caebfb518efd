"""``aohm walk [--steps N --step-length CM --step-height CM --cadence SPM] -o OUT``.

The goal-directed WALK (thesis section 3.2.1; aohm.motion.walk): the key-frames of a walk —
contact, recoil, passing, high point per step — at times set by the cadence, with the frames
between them inbetweened (aohm.interp, stage 1 and the planted-foot stage 2) unless
``--keys-only``. ``--from FILM`` starts the walk from that film's frame (its place and facing).
"""

from __future__ import annotations

from aohm.cli.output import floats, load_film, number, plural, print_json, save_output
from aohm.io.figure import default_skeleton
from aohm.io.registry import load_skeleton_as_film
from aohm.motion.walk import inbetween_walk, plan_walk
from aohm.policy import existing


def register(sub) -> None:
    p = sub.add_parser("walk", help="plan a walk: key-frames from steps, step length, height and cadence")
    p.add_argument("--steps", type=int, default=4, help="number of steps (default 4)")
    p.add_argument("--step-length", type=float, default=60.0, metavar="CM", help="step length in cm (default 60)")
    p.add_argument(
        "--step-height", type=float, default=10.0, metavar="CM", help="swing-foot clearance at passing, cm (default 10)"
    )
    p.add_argument("--cadence", type=float, default=100.0, metavar="SPM", help="steps per minute (default 100)")
    p.add_argument("--fps", type=float, default=25.0, help="frames per second of the film (default 25)")
    p.add_argument(
        "--figure",
        metavar="JOINT.FILE",
        help="figure to walk (default: the default figure that ships with the program)",
    )
    p.add_argument("--from", dest="start", metavar="FILM", help="start from this film's frame (its place and facing)")
    p.add_argument("--frame", type=int, default=1, help="frame of --from to start from (default 1)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--keys-only", action="store_true", help="write the key-frames only, without inbetweens")
    mode.add_argument(
        "--inbetween",
        dest="mode",
        nargs="?",
        const="linear",
        default=None,
        choices=("linear", "slerp", "spline"),
        help="how the frames between the keys are made, the stance feet kept planted: linear "
        "(WALK's default, with or without this option: the thesis's eq. 5 between keys "
        "close together), slerp or spline (the default of aohm interpolate)",
    )
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="where to write the film (.film or .bvh)")
    p.add_argument("--json", action="store_true", help="machine-readable summary")
    p.set_defaults(func=run)


def run(args) -> int:
    start = None
    if args.start:
        film = load_film(args.start)
        sk, figure = film.skeleton, film.figure
        start = film.load_frame(args.frame)
    elif args.figure:  # named as a loaded figure is: 'default' for data/joint.file, else its path
        film = load_skeleton_as_film(existing(args.figure))
        sk, figure = film.skeleton, film.figure
    else:
        sk, figure = default_skeleton(), "default"
    plan = plan_walk(sk, args.steps, args.step_length, args.step_height, args.cadence, args.fps, start, figure=figure)
    out = plan.keys if args.keys_only else inbetween_walk(plan, args.mode or "linear")
    dropped = save_output(out, args.output)
    advance = float(((plan.keys.roots[-1] - plan.keys.roots[0])[[0, 2]] ** 2).sum() ** 0.5)
    summary = {
        "output": str(args.output),
        "frames": len(out),
        "keys": out.key_numbers,
        "phases": plan.phases,
        "key_times": floats(plan.times),
        "seconds_per_step": plan.seconds_per_step,
        "advance": advance,
        "footholds": [floats(h) for h in plan.footholds],
        "dropped": dropped,
    }
    if args.json:
        print_json(summary)
        return 0
    print(
        f"{args.output}: {plural(args.steps, 'step')} of {args.step_length:g} cm at {args.cadence:g} steps/min — "
        f"{plural(len(plan.keys), 'key-frame')}, {plural(len(out), 'frame')} at {args.fps:g} fps "
        f"({number(plan.times[-1])} s), the body advances {number(advance, 4)} cm"
    )
    return 0
