"""``aohm envelope FILM --joint J [--frame N] [--json]``: the reach envelope of a wrist or an
ankle (``aohm.kinematics.envelope``) with the body as posed at frame N: its volume (cm³), its
bounding box and how far the joint is from its boundary (docs/design.md section 4's JSON shape)."""

from __future__ import annotations

from aohm.cli.output import DEFAULT_FIGURE, film_or_default, print_json, rounded, xyz
from aohm.kinematics.envelope import envelope_of


def register(sub) -> None:
    p = sub.add_parser("envelope", help="reach envelope of a wrist or an ankle: volume, bounds, margin")
    p.add_argument("film", nargs="?", default=None, help=f"a .film, a .bvh or a joint.file ({DEFAULT_FIGURE})")
    p.add_argument(
        "--joint", "-j", required=True, metavar="J", help="the end of a two-segment limb (RWRIST, LANKLE, ...)"
    )
    p.add_argument("--frame", type=int, default=1, help="frame whose body the limb hangs from, 1-based (default 1)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def run(args) -> int:
    film = film_or_default(args.film)
    sk = film.skeleton
    pose = film.load_frame(args.frame)  # FrameNumberError: exit 2
    env = envelope_of(sk, args.joint)  # UnknownJoint / EnvelopeError: exit 2
    bounds = env.bounds(sk, pose)
    margin = env.margin(sk, pose)
    rep = {
        "joint": args.joint,
        "frame": args.frame,
        "volume_cm3": round(env.volume, 3),
        "bounds": [rounded(bounds[0], 4), rounded(bounds[1], 4)],
        "margin_cm": round(margin, 4),
        "inside": margin >= 0,
        "reach_cm": rounded(env.reach, 4),
        "limb": list(env.limb.names),
    }
    if args.json:
        print_json(rep)
        return 0
    near, far = env.reach
    print(f"{args.joint} (via {env.limb.names[0]} and {env.limb.names[1]}), frame {args.frame}:")
    print(
        f"  volume   {env.volume / 1000:.2f} litres ({env.volume:.0f} cm³), {near:.1f} to {far:.1f} cm from "
        f"{env.limb.names[0]}"
    )
    print(f"  bounds   {xyz(bounds[0], '.2f')} to {xyz(bounds[1], '.2f')} cm")
    where = "inside" if margin >= 0 else "OUTSIDE"
    print(f"  margin   {abs(margin):.2f} cm {where} the boundary")
    return 0
