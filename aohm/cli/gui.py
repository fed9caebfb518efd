"""``aohm [gui] [FILM | --demo NAME] [--screenshot OUT.png --quit-after MS]``: the editor.

``--demo NAME`` opens one of the example films that ship inside the package (``films/`` in a
source checkout), or the demo motion capture (``--demo capture``), wherever the program was installed; it opens as a new film, so SAVE-FILM asks
where to keep it instead of writing into the installation."""

from __future__ import annotations

import os
import sys

from aohm import demo_film, demo_names
from aohm.errors import AohmError
from aohm.policy import existing


def register(sub) -> None:
    p = sub.add_parser("gui", help="the key-frame editor (the default command)")
    p.add_argument("film", nargs="?", help="a .film, a joint.file or a .bvh to open")
    p.add_argument(
        "--demo",
        metavar="NAME",
        help=f"open an example film, or the motion capture 'capture', by name ({', '.join(demo_names())})",
    )
    p.add_argument("--screenshot", metavar="OUT.png", help="save a picture of the window and quit")
    p.add_argument(
        "--quit-after", metavar="MS", type=int, help="quit after MS milliseconds (with --screenshot: take it then)"
    )
    p.add_argument("--size", metavar="WxH", default="1360x860", help="window size (default 1360x860)")
    p.add_argument(
        "--recover",
        action="store_true",
        help="open the newest unsaved changes an editor that crashed left behind (autosave)",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    if args.demo is not None and args.film is not None:
        raise AohmError(f"give a FILM or --demo {args.demo}, not both")
    if args.recover and (args.film is not None or args.demo is not None):
        raise AohmError("--recover opens what a crashed editor left; give no FILM or --demo with it")
    if args.recover:
        from aohm.editor.autosave import (
            orphans,
            recovery_folder,
        )  # the editor's rooms load with the editor, not with every command's parser

        if not orphans():
            raise AohmError(f"nothing to recover: no editor left unsaved changes in {recovery_folder()}")
    path = demo_film(args.demo) if args.demo is not None else existing(args.film)
    if args.quit_after is not None and args.quit_after < 0:
        raise AohmError("--quit-after: expected a number of milliseconds ≥ 0")
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        raise AohmError(f"--size: expected WIDTHxHEIGHT, found {args.size!r}") from None
    if sys.platform.startswith("linux") and not any(
        os.environ.get(v) for v in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")
    ):
        # Qt would abort the process with a core dump; say what to do instead
        raise AohmError(
            "no display to open the editor on: run it in a desktop session, or under "
            "xvfb-run for --screenshot (aohm render draws films without a window)"
        )
    # deferred: the editor's Qt and OpenGL (~200 ms, python -X importtime) load only when it opens;
    # every other command, and this one's checks above, start without them
    from aohm.ui.app import run as run_app

    return run_app(path, args.screenshot, args.quit_after, (w, h), demo=args.demo is not None, recover=args.recover)
