"""``aohm [gui] [FILM] [--screenshot OUT.png --quit-after MS]``: the editor."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from aohm.errors import AohmError


def register(sub) -> None:
    p = sub.add_parser("gui", help="the key-frame editor (the default command)")
    p.add_argument("film", nargs="?", help="a .film, a joint.file or a .bvh to open")
    p.add_argument("--screenshot", metavar="OUT.png", help="save a picture of the window and quit")
    p.add_argument("--quit-after", metavar="MS", type=int, help="quit after MS milliseconds "
                                                                 "(with --screenshot: take it then)")
    p.add_argument("--size", metavar="WxH", default="1360x860", help="window size (default 1360x860)")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.film is not None and not Path(args.film).exists():
        raise AohmError(f"{args.film}: no such file")
    if args.quit_after is not None and args.quit_after < 0:
        raise AohmError("--quit-after: expected a number of milliseconds ≥ 0")
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        raise AohmError(f"--size: expected WIDTHxHEIGHT, found {args.size!r}") from None
    if sys.platform.startswith("linux") and not any(os.environ.get(v) for v in
                                                    ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")):
        # Qt would abort the process with a core dump; say what to do instead
        raise AohmError("no display to open the editor on: run it in a desktop session, or under "
                        "xvfb-run for --screenshot (aohm render draws films without a window)")
    from aohm.ui.app import run as run_app

    return run_app(args.film, args.screenshot, args.quit_after, (w, h))
