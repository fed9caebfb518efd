"""``aohm key FILM --frame N [--joints J,…] [--remove] -o OUT``: make a frame a key, or not.

A key holds the pose the frame shows now (an inbetween keyed where it is changes nothing you see;
the frames around it then follow it as they follow every key). ``--joints`` keys only those
joints, on their own timing: the others keep following their own keys. ``--remove`` makes the
frame (or those joints at it) follow the keys around it again.
"""

from __future__ import annotations

from aohm.cli.output import DEFAULT_FIGURE, film_or_default, plural, print_json, save_output
from aohm.errors import AohmError


def register(sub) -> None:
    p = sub.add_parser(
        "key",
        help="make a frame a key (whole pose or some joints), or take its key away",
        description="Key frame N as it is now (every joint, or --joints only), or remove "
        "its key with --remove; the inbetweens around it follow.",
    )
    p.add_argument("film", nargs="?", help=f"a .film or .bvh ({DEFAULT_FIGURE})")
    p.add_argument("--frame", type=int, required=True, metavar="N", help="the frame (1-based)")
    p.add_argument("--joints", metavar="J,…", help="key (or unkey) only these joints, comma-separated")
    p.add_argument("--remove", action="store_true", help="take the key away: the frame follows its neighbours")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="where to write the film")
    p.add_argument("--json", action="store_true", help="machine-readable summary")
    p.set_defaults(func=run)


def joint_list(film, text: str | None):
    """Joint indices named by 'J,K,…' (UnknownJoint for a name the figure lacks: exit 2)."""
    if text is None:
        return None
    names = [w for w in text.split(",") if w]
    if not names:
        raise AohmError("--joints: give one or more joint names, comma-separated")
    return [film.skeleton.joint_index(n) for n in names]


def run(args) -> int:
    film = film_or_default(args.film)
    joints = joint_list(film, args.joints)
    film.load_frame(args.frame)  # FrameNumberError for a frame outside the film
    n = args.frame
    if args.remove:
        if joints is None and not film.keys[n - 1] and not film.joint_keys[n - 1].any():
            raise AohmError(f"frame {n} is not a key: nothing to remove")
        film.unkey(n, joints)
        if not film.keys.any():
            raise AohmError(f"frame {n} is the film's only key-frame: a film needs one to follow")
    elif joints is None:
        film.save_frame(film.load_frame(n), n, key=True)
    elif film.keys[n - 1]:
        raise AohmError(f"frame {n} is a whole key already: every joint is keyed there")
    else:
        film.key_joints(n, joints)
    dropped = save_output(film, args.output)
    if args.json:
        print_json(
            {
                "output": str(args.output),
                "frame": n,
                "keys": film.key_numbers,
                "joint_keys": film.joint_key_numbers(),
                "dropped": dropped,
            }
        )
        return 0
    what = "the whole pose" if joints is None else ", ".join(film.skeleton.names[j] for j in joints)
    print(
        f"{args.output}: frame {n} {'no longer keys' if args.remove else 'keys'} {what}; "
        f"{plural(len(film.key_numbers), 'whole key')}"
    )
    return 0
