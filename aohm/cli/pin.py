"""``aohm pin FILM --joint J --frames A B [--at X Y Z] [--blend N] -o OUT``: hold a joint at a
world point over frames A to B (without ``--at``: where it is at frame A); ``--list`` lists the
film's pins and whether the frames hold them, ``--remove J`` takes a joint's pins off.

The pinned limb is moved by reach over the range (``aohm.interp.pins``), the keys inside it
included. A pin the limb cannot hold at any of its frames is refused with the distance (exit 3);
one it holds over part of its frames is written, and the frames it cannot hold are named.
"""

from __future__ import annotations

import argparse

from aohm.cli.output import DEFAULT_FIGURE, film_label, film_or_default, plural, print_json, save_output
from aohm.errors import AohmError, Unreachable
from aohm.interp import live
from aohm.interp.pins import PIN_TOLERANCE, automatic_contacts, misses, set_pins
from aohm.kinematics.fk import forward
from aohm.model.pins import PinError, check_joint, make, make_release, overlapping


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, not {text!r}") from None


def register(sub) -> None:
    p = sub.add_parser(
        "pin",
        help="hold a joint at a world point over a range of frames",
        description="Pin JOINT of FILM at a world point (cm) over frames A to B, with a blend "
        "of N frames either side, and write the film to OUT; or list or remove "
        "the film's pins.",
    )
    p.add_argument("film", nargs="?", help=f"a .film ({DEFAULT_FIGURE})")
    p.add_argument("--joint", metavar="J", help="the joint to pin (a wrist, an ankle, any joint)")
    p.add_argument("--frames", nargs=2, type=int, metavar=("A", "B"), help="the first and last frame held")
    p.add_argument(
        "--at",
        nargs=3,
        type=_number,
        metavar=("X", "Y", "Z"),
        help="the world point, cm (default: where the joint is at frame A)",
    )
    p.add_argument(
        "--blend",
        type=int,
        default=0,
        metavar="N",
        help="frames either side over which the pin is taken up and let go (default 0)",
    )
    what = p.add_mutually_exclusive_group()
    what.add_argument("--list", action="store_true", help="list the film's pins")
    what.add_argument("--remove", metavar="J", help="take off the pins of joint J (with --frames: the one there)")
    what.add_argument(
        "--release",
        metavar="J",
        help="let go the inbetweener's automatic contact of J's hand or foot in the gaps inside --frames A B",
    )
    p.add_argument("-o", "--output", metavar="OUT", help="where to write the film")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def describe(film) -> list[dict]:
    missed = misses(film)
    return [
        {
            "joint": pin.joint,
            "frames": [pin.first, pin.last],
            "at": None if pin.at is None else [float(x) for x in pin.at],
            "blend": pin.blend,
            "release": pin.release,
            "not_held": [{"frames": [m.first, m.last], "worst_cm": m.worst} for m in missed if m.pin == i],
        }
        for i, pin in enumerate(film.pins or ())
    ]


def contacts_of(film) -> list[dict]:
    """The inbetweener's automatic contacts (stage 2), the released ones taken out."""
    sk = film.skeleton
    return [{"contact": name, "joint": sk.names[end], "frames": [a, b]} for a, b, name, end in automatic_contacts(film)]


def _list(film, args) -> int:
    rows = describe(film)
    auto = contacts_of(film)
    if args.json:
        print_json({"film": film_label(args.film), "pins": rows, "automatic_contacts": auto})
        return 0
    if not rows:
        print(f"{film_label(args.film)}: no pins")
    for pin, r in zip(film.pins or (), rows):
        held = (
            ""
            if pin.release
            else "  held"
            if not r["not_held"]
            else "  not held at "
            + ", ".join(f"{a}-{b} ({w:.3g} cm)" for (a, b), w in ((m["frames"], m["worst_cm"]) for m in r["not_held"]))
        )
        print(f"{pin.label()}{held}")
    for c in auto:
        print(
            f"automatic: the inbetweener holds the {c['contact']} ({c['joint']}) over frames "
            f"{c['frames'][0]}-{c['frames'][1]}"
        )
    return 0


def run(args) -> int:
    film = film_or_default(args.film)
    if args.list or (args.joint is None and args.remove is None and args.release is None):
        if args.output:
            raise AohmError("say what to change (--joint J --frames A B, or --remove J) to write a film")
        return _list(film, args)
    if not args.output:
        raise AohmError("give -o OUT: where to write the pinned film")
    out = film.copy()
    live.settle(out)
    pins = list(out.pins or ())
    if args.remove is not None:
        check_joint(out.skeleton, args.remove)
        gone = [
            p
            for p in pins
            if p.joint == args.remove
            and (args.frames is None or (p.first <= args.frames[1] and args.frames[0] <= p.last))
        ]
        if not gone:
            raise PinError(
                f"no pin on {args.remove} to remove (the film's pins: {'; '.join(p.label() for p in pins) or 'none'})"
            )
        set_pins(out, [p for p in pins if p not in gone])
        change = f"{plural(len(gone), 'pin')} on {args.remove} removed"
    elif args.release is not None:
        if args.frames is None:
            raise AohmError("give --frames A B: the frames whose gaps let the contact go")
        pin = make_release(out.skeleton, len(out), args.release, *args.frames)
        other = overlapping(pins, pin.joint, pin.first, pin.last)
        if other is not None:
            raise PinError(f"{pin.joint} has a pin over frames {other.first}-{other.last}: remove it first")
        j = out.skeleton.index[pin.joint]
        if not any(end == j and a >= pin.first and b <= pin.last for a, b, _, end in automatic_contacts(out)):
            raise PinError(
                f"the inbetweener holds no contact of {pin.joint} in a gap inside frames "
                f"{pin.first}-{pin.last} (aohm pin --list shows the contacts it holds)"
            )
        set_pins(out, [*pins, pin])
        change = pin.label()
    else:
        if args.frames is None:
            raise AohmError("give --frames A B: the frames the pin holds")
        a, b = args.frames
        check_joint(out.skeleton, args.joint)
        at = args.at
        if at is None:  # where it is: the joint's place at the pin's first frame
            make(out.skeleton, len(out), args.joint, a, b, (0, 0, 0), args.blend)  # the range first
            sh = None if out.shifts is None else out.shifts[[a - 1]]
            at = forward(out.skeleton, out.roots[[a - 1]], out.angles[[a - 1]], sh).positions[
                0, out.skeleton.index[args.joint]
            ]
        pin = make(out.skeleton, len(out), args.joint, a, b, at, args.blend)
        other = overlapping(pins, pin.joint, pin.first, pin.last)
        if other is not None:
            raise PinError(
                f"{pin.joint} is pinned already over frames {other.first}-{other.last}: "
                f"remove that pin first (aohm pin --remove {pin.joint})"
            )
        set_pins(out, [*pins, pin])
        change = f"{pin.label()}"
    live.settle(out)
    missed = [m for m in misses(out) if args.joint is not None and out.pins[m.pin].joint == args.joint]
    if args.joint is not None and missed:
        pin = out.pins[-1]
        frames = sum(m.last - m.first + 1 for m in missed)
        if frames == pin.last - pin.first + 1:
            rows = list(range(pin.first - 1, pin.last))
            sh = None if out.shifts is None else out.shifts[rows]
            got = forward(out.skeleton, out.roots[rows], out.angles[rows], sh).positions[
                :, out.skeleton.index[pin.joint]
            ]
            worst = float(((got - pin.point) ** 2).sum(axis=1).min() ** 0.5)
            raise Unreachable(
                f"{pin.joint} cannot reach ({', '.join(f'{float(x):.6g}' for x in pin.at)}) at any "
                f"of frames {pin.first}-{pin.last}: at best {worst:.3g} cm short; nothing written",
                worst,
            )
    dropped = save_output(out, args.output)
    if args.json:
        print_json({"output": str(args.output), "change": change, "pins": describe(out), "dropped": dropped})
        return 0
    print(f"{args.output}: {change} ({plural(len(out.pins or ()), 'pin')})")
    for m in missed:
        print(f"  {m.words()} (more than {PIN_TOLERANCE:g} cm)")
    return 0
