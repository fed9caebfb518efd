"""``aohm demo [NAME] [-o OUT]``: the example films and the motion capture that ship with the
program, listed, or one of them copied into this folder.

A page can then start from nothing but the installed program: docs/captures.md begins with
``aohm demo capture -o capture.bvh``. The copy is yours to change; the installation is never
written (as ``aohm gui --demo NAME`` opens a demo as a new film)."""

from __future__ import annotations

from pathlib import Path

from aohm import demo_film, demo_names
from aohm.errors import AohmError
from aohm.io.atomic import write_atomic


def register(sub) -> None:
    p = sub.add_parser(
        "demo", help="list the example films and the capture that ship with the program, or copy one here"
    )
    p.add_argument("name", nargs="?", metavar="NAME", help=f"the demo to copy ({', '.join(demo_names())})")
    p.add_argument(
        "-o", "--output", metavar="OUT", help="where to write the copy (default: the demo's file name, here)"
    )
    p.set_defaults(func=run)


def run(args) -> int:
    if args.name is None:
        for name in demo_names():
            print(f"{name:<16} {demo_film(name).name}")
        return 0
    source = demo_film(args.name)  # an unknown name: the message lists the demos
    out = Path(args.output) if args.output else Path(source.name)
    if out.suffix.lower() != source.suffix:
        raise AohmError(
            f"{out}: the demo {args.name} is a {source.suffix} file; name OUT with that suffix "
            f"(aohm convert changes the format)"
        )
    write_atomic(out, source.read_bytes())
    print(f"wrote {out}: the demo {source.stem}, copied from the program")
    return 0
