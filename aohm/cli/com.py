"""``aohm com FILM [--json]``: the centre of mass, the support polygon and balance of every frame
(``aohm.interp.balance``; docs/body.md).

Per frame: the whole-body centre of mass (de Leva's segment masses), the support polygon (the
floor points, x and z, of what touches the floor) and the signed distance of the centre of
mass's floor point from it (cm; > 0 outside, < 0 inside, none when nothing touches the floor).
"""

from __future__ import annotations

import numpy as np

from aohm.cli.check import height
from aohm.cli.output import DEFAULT_FIGURE, film_or_default, floats, print_json, xyz
from aohm.interp.balance import balance
from aohm.kinematics.fk import forward_film


def register(sub) -> None:
    p = sub.add_parser(
        "com",
        help="centre of mass, support polygon and balance of every frame",
        description="The whole-body centre of mass of every frame of FILM (de Leva 1996 "
        "segment masses), the support polygon of what touches the floor and "
        "the signed distance of the centre of mass's floor point from it "
        "(cm: positive outside, negative inside).",
    )
    p.add_argument("film", nargs="?", help=f"a .film, .bvh or joint.file ({DEFAULT_FIGURE})")
    p.add_argument("--floor", type=height, default=0.0, metavar="Y", help="floor height in cm (default 0)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def com_report(film, floor: float = 0.0) -> dict:
    b = balance(film.skeleton, forward_film(film), floor)
    frames = []
    for f in range(len(film)):
        d = float(b.distance[f])
        frames.append(
            {
                "frame": f + 1,
                "key": bool(film.keys[f]),
                "com": floats(b.com[f]),
                "support": [floats(p) for p in b.polygons[f]],
                "distance": d if np.isfinite(d) else None,
            }
        )
    return {"frames": frames}


def run(args) -> int:
    film = film_or_default(args.film)
    rep = com_report(film, args.floor)
    if args.json:
        print_json(rep)
        return 0
    print(f"{args.film}: centre of mass per frame (cm); balance: distance from the support polygon, > 0 outside")
    for r in rep["frames"]:
        d = r["distance"]
        where = "no support" if d is None else f"{d:8.2f} cm {'outside' if d > 0 else 'inside'}"
        print(
            f"  {r['frame']:5d}{'*' if r['key'] else ' '} {xyz(r['com'], '8.2f')}  {where}"
            f"  ({len(r['support'])} support corners)"
        )
    return 0
