"""``aohm layers FILM [--json]``: a film's animation layers; with ``--remove NAME``,
``--weight NAME W``, ``--mute NAME``, ``--unmute NAME``, ``--solo NAME``, ``--unsolo NAME`` or
``--rename NAME NEW`` and ``-o OUT``, the film with that layer changed.

Layers are added by ``aohm apply ... --range A B --layer NAME`` and flattened into the frames by
``aohm bake``. Removing a layer gives the frames beneath back as they were.
"""

from __future__ import annotations

import numpy as np

from aohm.cli.output import DEFAULT_FIGURE, film_label, film_or_default, plural, print_json, save_output
from aohm.errors import AohmError
from aohm.interp import live
from aohm.interp.layers import past_limits, past_limits_words, set_layers
from aohm.model.layers import LayerError, check_name, check_weight, find, playing


def register(sub) -> None:
    p = sub.add_parser(
        "layers",
        help="list, reweight, mute or remove a film's animation layers",
        description="List FILM's animation layers, or change one and write the film to OUT.",
    )
    p.add_argument("film", nargs="?", help=f"a .film ({DEFAULT_FIGURE})")
    what = p.add_mutually_exclusive_group()
    what.add_argument("--remove", metavar="NAME", help="take the layer off (the frames beneath come back)")
    what.add_argument("--weight", nargs=2, metavar=("NAME", "W"), help="set the layer's weight (0 to 1)")
    what.add_argument("--mute", metavar="NAME", help="switch the layer off (kept in the film)")
    what.add_argument("--unmute", metavar="NAME", help="switch a muted layer on again")
    what.add_argument("--solo", metavar="NAME", help="play only the soloed layers")
    what.add_argument("--unsolo", metavar="NAME", help="take the layer's solo off")
    what.add_argument("--rename", nargs=2, metavar=("NAME", "NEW"), help="give the layer another name")
    p.add_argument("-o", "--output", metavar="OUT", help="where to write the changed film")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def describe(film) -> list[dict]:
    on = {id(lay) for lay in playing(film.layers)}
    sk = film.skeleton
    return [
        {
            "name": lay.name,
            "range": [lay.first, lay.last],
            "falloff": lay.falloff,
            "weight": lay.weight,
            "blend": lay.blend,
            "mute": lay.mute,
            "solo": lay.solo,
            "playing": id(lay) in on,
            "keys": [int(f) + 1 for f in lay.key_frames],
            "moves": (["root"] if lay.root else []) + [sk.names[j] for j in np.flatnonzero(lay.joints)],
        }
        for lay in film.layers or ()
    ]


def run(args) -> int:
    film = film_or_default(args.film)
    layers = list(film.layers or ())
    change = None
    if args.remove is not None:
        i = find(layers, args.remove)
        del layers[i]
        change = f"layer {args.remove} removed"
    elif args.weight is not None:
        name, w = args.weight
        i = find(layers, name)
        layers[i] = layers[i].with_(weight=check_weight(w))
        change = f"layer {name} at weight {layers[i].weight:g}"
    elif args.rename is not None:
        name, new = args.rename
        i = find(layers, name)
        check_name(new)
        if any(lay.name == new for lay in layers):
            raise LayerError(f"the film has a layer called {new!r} already")
        layers[i] = layers[i].with_(name=new)
        change = f"layer {name} renamed {new}"
    else:
        for flag, attr, value, word in (
            ("mute", "mute", True, "muted"),
            ("unmute", "mute", False, "unmuted"),
            ("solo", "solo", True, "soloed"),
            ("unsolo", "solo", False, "unsoloed"),
        ):
            name = getattr(args, flag)
            if name is not None:
                i = find(layers, name)
                layers[i] = layers[i].with_(**{attr: value})
                change = f"layer {name} {word}"
    if change is None:
        if args.output:
            raise AohmError(
                "say what to change (--remove, --weight, --mute, --unmute, --solo, --unsolo, --rename) to write a film"
            )
        rows = describe(film)
        pushed = past_limits(film)
        if args.json:
            print_json({"film": film_label(args.film), "layers": rows, "past_limits": pushed})
            return 0
        if not rows:
            print(f"{film_label(args.film)}: no layers")
        for r in rows:
            state = (
                "muted"
                if r["mute"]
                else ("solo" if r["solo"] else ("on" if r["playing"] else "off (another is soloed)"))
            )
            print(
                f"{r['name']:<16} frames {r['range'][0]}-{r['range'][1]}"
                + (f" ±{r['falloff']}" if r["falloff"] else "")
                + f"  weight {r['weight']:g}  {r['blend']}  {state}  moves {', '.join(r['moves']) or 'nothing'}"
                + f"  {plural(len(r['keys']), 'key')}"
            )
        for r in pushed:  # stopped at the limits: the animator may lower the weight or the layer's keys
            print(f"  {past_limits_words(r)}")
        return 0
    if not args.output:
        raise AohmError("give -o OUT: where to write the changed film")
    out = film.copy()
    live.settle(out)
    set_layers(out, tuple(layers))
    dropped = save_output(out, args.output)
    if args.json:
        print_json({"output": str(args.output), "change": change, "layers": describe(out), "dropped": dropped})
        return 0
    print(f"{args.output}: {change} ({plural(len(layers), 'layer')} left)")
    return 0
