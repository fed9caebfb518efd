"""``aohm apply [FILM] --command NAME [--frame N | --append] -o OUT``: apply a menu command.

The command runs on frame N (default 1) and the result replaces that frame, or — with
``--append`` — runs on the last frame and is added after it as a new key-frame (docs/design.md
section 4). Refused steps (a rotation that would leave a joint limit, an unreachable goal)
are listed on stderr and the rest of the command still runs (thesis section 2.3). The library is
the system commands packaged with the program (data/m-com.file in a checkout) plus the
animator's user file; broken commands in it are reported and skipped.
``--range A B [--falloff N]`` applies the command's change as a layer instead: what it
changed at frame N (default A) is added to every frame A..B and blended in and out over N frames
either side (``aohm.motion.layer``), so an edit on a dense film does not pop. With ``--layer NAME``
the change becomes an animation layer that stays one (``aohm.model.layers``): it can
be reweighted, muted or removed later (``aohm layers``) instead of being written into every frame.
"""

from __future__ import annotations

import sys

import numpy as np

from aohm.cli.output import DEFAULT_FIGURE, film_or_default, floats, plural, print_json, save_output
from aohm.errors import AohmError
from aohm.interp import live
from aohm.interp.layers import layer_of_edit, set_layers
from aohm.model.layers import LayerError, check_name, check_weight
from aohm.motion.command import UnknownCommand, apply_command
from aohm.motion.layer import Layered, check_range, layer_edit
from aohm.motion.library import SYSTEM_FILE, load_library, skipped_messages, why_skipped
from aohm.policy import existing


def register(sub) -> None:
    p = sub.add_parser("apply", help="apply a menu command (STEP-RIGHT, SIT, ...) to a frame")
    p.add_argument(
        "film",
        nargs="?",
        default=None,
        help=f"a .film, a .bvh or a joint.file, a one-frame film in the initial orientation ({DEFAULT_FIGURE})",
    )
    p.add_argument("--command", "-c", metavar="NAME", help="menu command name (see --list)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--frame", type=int, metavar="N", help="frame to change, 1-based (default 1)")
    where.add_argument("--append", action="store_true", help="apply to the last frame and add the result after it")
    p.add_argument(
        "--range",
        type=int,
        nargs=2,
        metavar=("A", "B"),
        default=None,
        help="layer the command's change over frames A to B (1-based) instead of changing one frame",
    )
    p.add_argument(
        "--falloff",
        type=int,
        metavar="N",
        default=None,
        help="with --range: blend the layer in and out over N frames either side (default 0)",
    )
    p.add_argument(
        "--layer",
        metavar="NAME",
        default=None,
        help="with --range: add the change as an animation layer NAME (see 'aohm layers') "
        "instead of writing it into every frame",
    )
    p.add_argument(
        "--blend",
        choices=("additive", "override"),
        default="additive",
        help="with --layer: add the change to each frame (additive, default) or replace the "
        "joints it moved with the edited pose (override)",
    )
    p.add_argument(
        "--weight", type=float, metavar="W", default=1.0, help="with --layer: the layer's weight, 0 to 1 (default 1)"
    )
    p.add_argument("-o", "--output", metavar="OUT", help="where to write the film (.film or .bvh)")
    p.add_argument(
        "--commands",
        metavar="FILE",
        default=None,
        help="system command file (default: the m-com.file of system commands that ships with the program)",
    )
    p.add_argument(
        "--user-commands",
        metavar="FILE",
        default=None,
        help="the animator's command file (default ~/.config/aohm/user-m-com.file)",
    )
    p.add_argument("--list", action="store_true", help="list the commands and exit")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def run(args) -> int:
    film = film_or_default(args.film)  # --list alone: the commands as the default figure reads them
    skeleton = film.skeleton
    library, errors = load_library(existing(args.commands) or SYSTEM_FILE, args.user_commands, skeleton)
    for line in skipped_messages(errors):  # a broken command is skipped; an unreadable file is just reported
        print(f"aohm: warning: {line}", file=sys.stderr)
    if args.list:
        rows = [
            {"name": n, "system": library.get(n).system, "operations": len(library.get(n).operations)}
            for n in library.names()
        ]
        if args.json:
            print_json({"commands": rows, "errors": [str(e) for e in errors]})
        else:
            for r in rows:
                print(
                    f"{r['name']:<16} {'system' if r['system'] else 'user  '} {plural(r['operations'], 'operation'):>14}"
                )
        return 0
    if not args.command:
        raise AohmError("give --command NAME (or --list to see the commands)")
    if not args.output:
        raise AohmError("give -o OUT: where to write the film")
    try:
        command = library.get(args.command)  # unknown names: UnknownCommand, exit 2
    except UnknownCommand:
        why = why_skipped(errors, args.command)  # written, but skipped when its file was read
        if why is None:
            raise
        raise AohmError(f"menu command {args.command.upper()!r} was skipped: {why}") from None
    if args.falloff is not None and args.range is None:
        raise AohmError("--falloff needs --range A B: the frames the layer covers")
    if args.range is not None and args.append:
        raise AohmError("--range layers the change over frames of the film; it cannot --append")
    if args.range is not None:
        check_range(film, args.range[0], args.range[1], args.falloff or 0)
    if args.layer is not None:
        if args.range is None:
            raise AohmError("--layer needs --range A B: the frames the layer covers")
        check_name(args.layer)
        check_weight(args.weight)
        if film.layers and any(lay.name == args.layer for lay in film.layers):
            raise LayerError(f"the film has a layer called {args.layer!r} already")
    default = args.range[0] if args.range is not None else 1
    source = len(film) if args.append else (args.frame if args.frame is not None else default)
    pose = film.load_frame(source)  # bad frame numbers: FrameNumberError, exit 2
    result = apply_command(film.skeleton, pose, command, library)
    layered = layer = None
    if args.layer is not None:
        a, b = args.range
        layer = layer_of_edit(
            film, args.layer, pose, result.pose, source, a, b, args.falloff or 0, args.weight, args.blend
        )
        out, target = film.copy(), source
        live.settle(out)
        set_layers(out, (*(out.layers or ()), layer))
        w = layer.envelope(np.arange(len(out)))
        layered = Layered(out, w if (layer.joints.any() or layer.root) else np.zeros_like(w), [])
    elif args.range is not None:
        layered = layer_edit(film, pose, result.pose, args.range[0], args.range[1], args.falloff or 0)
        out, target = layered.film, source
    else:
        out = film.copy()
        target = out.save_frame(result.pose, len(out) + 1 if args.append else source, key=True)
    dropped = save_output(out, args.output)
    for msg in result.refused:
        print(f"aohm: refused: {msg}", file=sys.stderr)
    if args.json:
        sk = film.skeleton
        changed = {
            n: floats(result.pose.angles[i])
            for i, n in enumerate(sk.names)
            if (result.pose.angles[i] != pose.angles[i]).any()
        }
        layer = (
            None
            if layered is None
            else {
                "name": args.layer,
                "blend": args.blend if args.layer else None,
                "weight": args.weight if args.layer else None,
                "range": list(args.range),
                "falloff": args.falloff or 0,
                "frames": layered.changed_frames,
                "weights": floats(layered.weights[np.array(layered.changed_frames, int) - 1]),
                "corrected": [{"frame": f, "joint": j} for f, j in layered.corrected],
            }
        )
        print_json(
            {
                "command": command.name,
                "frame": target,
                "appended": bool(args.append),
                "layer": layer,
                "output": str(args.output),
                "refused": result.refused,
                "changed": changed,
                "root": floats(result.pose.root),
                "dropped": dropped,
                "errors": [str(e) for e in errors],
            }
        )
        return 0
    how = f"added as frame {target}" if args.append else f"frame {target}"
    if layered is not None:
        a, b = args.range
        n = args.falloff or 0
        how = (
            f"its change at frame {target} {'added as layer ' + args.layer + ' ' if args.layer else ''}"
            f"layered over frames {a}-{b}"
            + (f", blending over {plural(n, 'frame')} either side" if n else "")
            + f" ({plural(len(layered.changed_frames), 'frame')} changed"
            + (f", {plural(len(layered.corrected), 'state')} kept inside joint limits" if layered.corrected else "")
            + ")"
        )
    print(
        f"{args.output}: {command.name} applied, {how}"
        + (f"; {plural(len(result.refused), 'step')} refused" if result.refused else "")
    )
    return 0
