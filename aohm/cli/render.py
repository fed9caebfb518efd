"""``aohm render FILM -o OUT.png|.gif|.mp4|DIR``: pictures of a film, off screen.

A .png gets one frame (``--frame``, default 1); a .gif, .mp4 or folder gets the whole film,
or just ``--frame N``. The camera frames the whole film, each view on its own so the figure
fills it; joint markers only with ``--markers``. Long renders print a progress line on stderr.
"""

from __future__ import annotations

import sys
import time

from aohm.cli.output import DEFAULT_FIGURE, film_or_default
from aohm.errors import AohmError
from aohm.io.raster import gif_note, raster_kind

#: The layouts of ``aohm.render.views.LAYOUTS``, written out so that building the command's
#: parser (which every ``aohm`` command does) imports no drawing code; tests/cli/test_start.py
#: keeps the two equal.
LAYOUTS = ("quad", "front", "side", "top", "iso")


def register(sub) -> None:
    p = sub.add_parser("render", help="draw a film to PNG, a numbered PNG folder, GIF or MP4")
    p.add_argument("film", nargs="?", default=None, help=f"a .film, .bvh or joint.file ({DEFAULT_FIGURE})")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="OUT.png, OUT.gif, OUT.mp4 or a folder")
    p.add_argument(
        "--view",
        default="quad",
        metavar="VIEW",
        help=f"{' | '.join(LAYOUTS)} (default quad: top, isometric, front and side together)",
    )
    p.add_argument("--size", default="640x480", metavar="WxH", help="picture size in pixels (default 640x480)")
    p.add_argument("--frame", type=int, default=None, metavar="N", help="draw only frame N (1-based)")
    p.add_argument("--perspective", action="store_true", help="perspective instead of parallel projection")
    p.add_argument(
        "--onion",
        nargs="?",
        type=int,
        const=3,
        default=None,
        metavar="N",
        help="onion skin: N frames (default 3) each side of the drawn one, fading; "
        "a large N shows key-frames and every inbetween together (thesis Fig. 3.14 d-e)",
    )
    p.add_argument("--path", default=None, metavar="JOINT", help="draw this joint's motion path")
    p.add_argument("--scale", type=float, default=100.0, metavar="PCT", help="SCALE in per cent (default 100)")
    p.add_argument("--theme", choices=("dark", "light"), default="dark")
    p.add_argument(
        "--markers",
        action="store_true",
        help="draw the joints as dots (off by default: at small sizes they swamp the figure)",
    )
    p.add_argument(
        "--balance",
        action="store_true",
        help="draw the centre of mass (a ball, green in balance, red "
        "out of it), its floor point and the support polygon",
    )
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.set_defaults(func=run)


class _Progress:
    """A one-line progress report, shown only for renders that take a while."""

    def __init__(self, out, enabled: bool):
        self.out, self.enabled = out, enabled
        self.t0 = time.perf_counter()
        self.shown = False

    def __call__(self, done: int, total: int) -> None:
        if not self.enabled or total < 2:
            return
        elapsed = time.perf_counter() - self.t0
        if elapsed < 0.5 and done < total:
            return
        if done == total or not self.shown or done % 10 == 0:
            rate = done / elapsed if elapsed > 0 else 0.0
            self.out.write(f"\rrendering frame {done}/{total}  {rate:5.0f} frames/s")
            self.out.flush()
            self.shown = True

    def end(self) -> None:
        if self.shown:
            self.out.write("\n")
            self.out.flush()


def run(args) -> int:
    # cheap checks before any file is read or any context made
    # deferred: the drawing code (moderngl through aohm.render) is for this command only
    from aohm.render.offscreen import export, parse_size
    from aohm.render.views import Views

    width, height = parse_size(args.size)
    if args.onion is not None and args.onion < 0:
        raise AohmError(f"--onion takes a number of frames of 0 or more, not {args.onion}")
    Views(layout=args.view).set_scale(args.scale)
    raster_kind(args.output)
    film = film_or_default(args.film)
    path_joint = film.skeleton.joint_index(args.path) if args.path else None
    progress = _Progress(sys.stderr, not args.quiet)
    try:
        n = export(
            film,
            args.output,
            width,
            height,
            layout=args.view,
            perspective=args.perspective,
            scale_percent=args.scale,
            frame=args.frame,
            onion=args.onion or 0,
            path_joint=path_joint,
            theme=args.theme,
            progress=progress,
            markers=args.markers,
            fill_views=True,
            balance=args.balance,
        )
    finally:
        progress.end()
    print(
        f"wrote {n} picture{'s' if n != 1 else ''} ({width}×{height}) to {args.output}"
        + gif_note(args.output, len(film), film.fps, n)
    )
    return 0
