"""``aohm info PATH [--json]``: what a figure, film or BVH file holds."""

from __future__ import annotations

from aohm import DATA_DIR
from aohm.cli.output import load_film, plural, print_json, ranges
from aohm.io.registry import kind_of
from aohm.io.units import UNIT_WORDS, UNITS, guess_unit
from aohm.model.anatomy import convention
from aohm.model.pose import limit_mask


def register(sub) -> None:
    p = sub.add_parser("info", help="summary of a figure, film or BVH file")
    p.add_argument(
        "path", nargs="?", default=None, help="a joint.file, a .film or a .bvh (default: the default figure)"
    )
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def summary(path) -> dict:
    kind = kind_of(path)
    film = load_film(path)
    sk = film.skeleton
    outside = ~limit_mask(sk, film.angles) if len(film) else None
    return {
        "kind": kind,
        "path": str(path),
        "root": sk.root,
        "joints": [
            {
                "name": n,
                "parent": sk.parent_of(n),
                "motions": list(sk.motions[i]),
                "display_name": sk.display_names[i],
                "segment_length": float(sk.segment_lengths[i]),
                # the anatomical axes it reads in (docs/design.md section 3), none for a capture's
                "anatomical": list(convention(sk, i).words) if convention(sk, i) is not None else [],
            }
            for i, n in enumerate(sk.names)
        ],
        "end_effectors": list(sk.effector_names),
        "height": float(sk.height),
        # a BVH carries no unit: the one its height suggests (a capture in inches
        # is no 60 cm figure); figure files and films are in cm
        "unit": guess_unit(sk.height)[0] if kind == "bvh" else "cm",
        "frames": len(film),
        "fps": film.fps,
        "keys": film.key_numbers,
        "joint_keys": film.joint_key_numbers(),
        "baked_frames": [int(i) + 1 for i in film.baked.nonzero()[0]],
        "frames_outside_limits": [
            int(i) + 1 for i in (outside.any(axis=1).nonzero()[0] if outside is not None else [])
        ],
        # the animation layers over the keys and the pins (as aohm layers / aohm pin --list give them)
        "layers": _layers(film),
        "pins": _pins(film),
    }


def run(args) -> int:
    info = summary(args.path if args.path is not None else DATA_DIR / "joint.file")
    if args.json:
        print_json(info)
        return 0
    height = f"height {info['height']:.1f} cm"
    if info["unit"] != "cm":
        cm = info["height"] * UNITS[info["unit"]]
        height = (
            f"height {info['height']:.1f} in the file's units, which look like {UNIT_WORDS[info['unit']]} "
            f"({cm:.1f} cm: aohm convert --units {info['unit']})"
        )
    print(f"{info['path']}: {info['kind']}, {plural(len(info['joints']), 'joint')}, root {info['root']}, {height}")
    print(
        f"  {plural(info['frames'], 'frame')} at {info['fps']:g} fps; "
        f"{'key-frame' if len(info['keys']) == 1 else 'key-frames'} {ranges(info['keys'])}"
    )
    for name, frames in info["joint_keys"].items():
        print(f"  {name} keyed on its own at {ranges(frames)}")
    if info["baked_frames"]:
        print(f"  baked inbetweens (kept as saved): {ranges(info['baked_frames'])}")
    width = max(len(j["name"]) for j in info["joints"])
    for j in info["joints"]:
        axes = f"  ({', '.join(j['anatomical'])})" if j["anatomical"] else ""
        print(f"  {j['name']:<{width}}  parent {j['parent'] or '-':<{width}}  {' + '.join(j['motions'])}{axes}")
    if info["frames_outside_limits"]:
        print(f"  frames outside joint limits: {ranges(info['frames_outside_limits'])}")
    for lay in info["layers"]:
        state = "muted" if lay["mute"] else ("playing" if lay["playing"] else "not playing (another is soloed)")
        print(
            f"  layer {lay['name']}: frames {lay['range'][0]}-{lay['range'][1]}, {lay['blend']} at weight "
            f"{lay['weight']:g}, {state}, moves {', '.join(lay['moves']) or 'nothing'}"
        )
    for pin in info["pins"]:
        if pin["release"]:
            print(f"  contact of {pin['joint']} released: frames {pin['frames'][0]}-{pin['frames'][1]}")
            continue
        x, y, z = pin["at"]
        held = (
            "held"
            if not pin["not_held"]
            else "not held at " + ", ".join(f"{m['frames'][0]}-{m['frames'][1]}" for m in pin["not_held"])
        )
        print(
            f"  pin {pin['joint']}: frames {pin['frames'][0]}-{pin['frames'][1]} at ({x:.6g}, {y:.6g}, {z:.6g}), {held}"
        )
    return 0


def _layers(film) -> list[dict]:
    """The film's layers as ``aohm layers`` lists them (its module, and the inbetweener behind
    it, imported only for a film that has layers: info starts fast)."""
    if not film.layers:
        return []
    from aohm.cli.layers import describe

    return describe(film)


def _pins(film) -> list[dict]:
    """The film's pins as ``aohm pin --list`` gives them (imported only for a film with pins)."""
    if not film.pins:
        return []
    from aohm.cli.pin import describe

    return describe(film)
