"""``aohm pose [PATH] [--frame N] [--json]``: world positions of every joint at frame N, its
state (θ, φ, ψ) and its anatomical values (flexion, abduction, rotation: aohm.model.anatomy)."""

from __future__ import annotations

import numpy as np

from aohm.cli.output import DEFAULT_FIGURE, film_or_default, floats, print_json, xyz
from aohm.interp.balance import centre_of_mass
from aohm.kinematics.fk import forward_pose, named_positions
from aohm.model.anatomy import pose_anatomical


def register(sub) -> None:
    p = sub.add_parser("pose", help="world positions and states of every joint at one frame")
    p.add_argument("path", nargs="?", default=None, help=f"a joint.file, a .film or a .bvh ({DEFAULT_FIGURE})")
    p.add_argument("--frame", type=int, default=1, help="frame number, 1-based (default 1)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def pose_report(film, frame: int) -> dict:
    pose = film.load_frame(frame)
    sk = film.skeleton
    posed = forward_pose(sk, pose)
    return {
        "frame": frame,
        "key": film.is_key(frame),
        "root": floats(pose.root),
        "com": floats(centre_of_mass(sk, posed)),  # the whole-body centre of mass (aohm com)
        "positions": {n: floats(v) for n, v in named_positions(sk, posed).items()},
        "states": {n: floats(pose.angles[i]) for i, n in enumerate(sk.names)},
        # flexion, abduction, rotation, ... in degrees, zero at rest (docs/design.md section 3);
        # only the joints that have a reading (a capture's joints have none)
        "anatomical": {
            n: {w: v + 0.0 for w, v in axes.items()} for n, axes in pose_anatomical(sk, pose.angles).items()
        },
        # joints that slide (a capture's position channels below the root): cm from their offset
        "shifts": {sk.names[i]: floats(pose.shift_array()[i]) for i in np.flatnonzero(sk.translating)},
    }


def run(args) -> int:
    film = film_or_default(args.path)
    rep = pose_report(film, args.frame)
    if args.json:
        print_json(rep)
        return 0
    print(
        f"frame {rep['frame']} of {len(film)} ({'key-frame' if rep['key'] else 'inbetween'}), "
        f"root at {xyz(rep['root'], '8.3f')}, centre of mass at {xyz(rep['com'], '8.3f')}"
    )
    width = max(map(len, rep["positions"]))
    for n, p in rep["positions"].items():
        st = rep["states"].get(n)
        extra = f"   θ {st[0]:8.3f}  φ {st[1]:8.3f}  ψ {st[2]:8.3f}" if st else ""
        if n in rep["shifts"]:
            extra += f"   slid {xyz(rep['shifts'][n], '7.3f')}"
        print(f"  {n:<{width}}  {xyz(p, '8.3f')}{extra}")
    if rep["anatomical"]:
        print("anatomical values, degrees (zero at rest; + flexion, abduction, internal rotation):")
        for n, axes in rep["anatomical"].items():
            print(f"  {n:<{width}}  " + "  ".join(f"{w} {v:8.2f}" for w, v in axes.items()))
    return 0
