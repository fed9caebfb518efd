"""``aohm position [FILM --frame N] --joint J --goal X Y Z [--swivel closest|largest|DEG] [--json] [-o OUT]``

Joint positioning from the command line (thesis section 3.2.1; ``aohm.kinematics.positioning``).
With no FILM the default figure's initial orientation is used. Prints the status, the reason
when the goal is out of reach, the new (θ, φ, ψ) of every joint that changed, where the joint
ended up and the distance left. Exit 3 when unreachable, 2 for bad input; with ``-o`` the film
is written with the changed frame (only when the goal was reached; the input is never touched).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from aohm.cli.output import DEFAULT_FIGURE, floats, load_film, number, print_json, save_output, xyz
from aohm.errors import AohmError
from aohm.io.figure import default_skeleton
from aohm.kinematics.positioning import position_joint
from aohm.model.film import Film
from aohm.motion.operations import check_place


def _swivel(text: str):
    if text in ("closest", "largest"):
        return text
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected closest, largest or an angle in degrees, not {text!r}") from None
    if not np.isfinite(value):
        raise argparse.ArgumentTypeError(f"the swivel angle must be a finite number, not {text!r}")
    return value


def register(sub) -> None:
    p = sub.add_parser(
        "position",
        help="put a joint on a 3-D goal (the solver finds the joint angles)",
        description="Put a joint on a goal position; the joints above it are solved "
        "within their limits (analytic reach for wrists and ankles).",
    )
    p.add_argument("film", nargs="?", help=f"a .film, .bvh or joint.file ({DEFAULT_FIGURE})")
    p.add_argument("--frame", type=int, default=1, help="frame number, 1-based (default 1)")
    p.add_argument("--joint", required=True, help="the joint (or end-effector, e.g. RWRIST.end) to move")
    p.add_argument("--goal", required=True, type=float, nargs=3, metavar=("X", "Y", "Z"), help="goal in world cm")
    p.add_argument(
        "--swivel",
        type=_swivel,
        default="closest",
        metavar="closest|largest|DEG",
        help="how to turn the elbow/knee about the limb's axis: closest to the current pose "
        "(default), the middle of the widest allowed range, or an angle in degrees "
        "(0 = the elbow back / the knee forward)",
    )
    p.add_argument(
        "--pole",
        type=float,
        nargs=3,
        metavar=("X", "Y", "Z"),
        default=None,
        help="point the elbow/knee towards this world point (overrides --swivel)",
    )
    p.add_argument(
        "--keep",
        nargs="+",
        default=[],
        metavar="JOINT",
        help="joints or end-effectors that must stay where they are (e.g. LANKLE RANKLE)",
    )
    p.add_argument(
        "--project", action="store_true", help="for a goal off the sphere a joint moves on, use the nearest point on it"
    )
    p.add_argument(
        "--best-effort",
        action="store_true",
        help="when unreachable, report the pose that gets as close as the limits allow",
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("-o", "--output", metavar="OUT", help="write the film with the changed frame here")
    p.set_defaults(func=run)


def _load(args):
    if args.film is None:
        return Film.single(default_skeleton())
    return load_film(args.film)


def report(result, frame: int, skeleton) -> dict:
    out = {
        "status": result.status,
        "reason": result.reason,
        "changed": {n: floats(v) for n, v in result.changed.items()},
        "achieved": floats(result.achieved),
        "distance": float(result.distance),
        "frame": frame,
        "method": result.method,
        "root": floats(result.pose.root),
    }
    if result.intervals is not None:
        out["swivel_intervals"] = [[float(np.degrees(s)), float(np.degrees(e))] for s, e in result.intervals]
    if result.swivel is not None:
        out["swivel"] = float(np.degrees(result.swivel))
    return out


def run(args) -> int:
    goal = np.asarray(args.goal, float)
    if not np.all(np.isfinite(goal)):
        raise AohmError(f"the goal {goal.tolist()} is not a finite point")
    check_place(goal, f"the goal of {args.joint}")  # beyond ±1e12 cm distances overflow
    film = _load(args)
    pose = film.load_frame(args.frame)
    swivel = np.asarray(args.pole, float) if args.pole is not None else args.swivel
    result = position_joint(
        film.skeleton,
        pose,
        args.joint,
        goal,
        swivel=swivel,
        project=args.project,
        best_effort=args.best_effort,
        keep=tuple(args.keep),
    )
    rep = report(result, args.frame, film.skeleton)
    if args.output and result.reached:
        out = film.copy()
        out.save_frame(result.pose, args.frame, key=True)  # an edited frame is a key; its gaps follow
        dropped = save_output(out, args.output)
        rep["written"] = str(args.output)
        if dropped:
            rep["dropped"] = list(dropped)
    if args.json:
        print_json(rep)
    else:
        _print(rep, args.joint)
    return 0 if result.reached else 3


def _print(rep: dict, joint: str) -> None:
    if rep["status"] == "reached":
        print(
            f"reached: {joint} at {xyz(rep['achieved'])}, {number(rep['distance'])} cm from the goal ({rep['method']})"
        )
    else:  # a refusal is a message: on stderr with the others (exit status 3)
        print(f"unreachable: {rep['reason']}", file=sys.stderr)
        print(
            f"  {joint} stays at {xyz(rep['achieved'])}, {number(rep['distance'], 4)} cm from the goal", file=sys.stderr
        )
    if rep["status"] == "reached" and rep["method"] == "translate":
        print(f"  the body moved: root at {xyz(rep['root'])}")
    for n, (t, p, s) in rep["changed"].items():
        print(f"  {n:<12} θ {t:9.4f}  φ {p:9.4f}  ψ {s:9.4f}")
    if rep.get("swivel_intervals") is not None and rep["status"] == "reached":
        ivs = ", ".join(f"[{s:.2f}°, {e:.2f}°]" for s, e in rep["swivel_intervals"])
        print(f"  swivel {rep.get('swivel', float('nan')):.2f}° within {ivs or 'nothing'}")
    if "written" in rep:
        print(f"  wrote {rep['written']}")
