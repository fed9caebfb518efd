"""``aohm convert [IN] OUT``: film <-> BVH by suffix (docs/design.md section 4).

IN may be a film (.film), a figure (.file: a one-frame film) or a capture (.bvh); OUT a .film
(a capture's figure is embedded so the film stands on its own), a .bvh, or a .file (the
figure alone, e.g. to look at the skeleton a capture brings). The message says what the
target format could not keep, and for BVH how it was written (axes, units, rotation order).
``--scale S`` multiplies every length (the figure and its path) by S; ``--units cm|m|in|auto``
reads the input as that unit and converts to cm (``auto`` picks the unit from the figure's
height and says which: ``aohm.io.units``). A bad scale is refused before anything is read.
"""

from __future__ import annotations

from pathlib import Path

from aohm import DATA_DIR
from aohm.cli.output import DEFAULT_FIGURE, plural, print_json, save_output
from aohm.io.bvh_export import export_message
from aohm.io.registry import kind_of, read, write
from aohm.io.units import check_scale, resolve_scale, scaled_film
from aohm.policy import existing


def register(sub) -> None:
    p = sub.add_parser("convert", help="convert between films and BVH (by suffix)")
    p.add_argument("input", nargs="?", default=None, help=f"a .film, .bvh or joint.file ({DEFAULT_FIGURE})")
    p.add_argument("output", help="a .film, .bvh, or .file (the figure only)")
    units = p.add_mutually_exclusive_group()
    units.add_argument(
        "--scale",
        default=None,
        metavar="S",
        help="multiply every length (figure and path) by S, a finite number above 0",
    )
    units.add_argument(
        "--units",
        choices=("cm", "m", "in", "auto"),
        default=None,
        help="the input's unit, converted to cm (auto: picked from the figure's height)",
    )
    p.add_argument("--json", action="store_true", help="machine-readable report")
    p.set_defaults(func=run)


def convert(src, dst, scale=None, units=None) -> dict:
    out_kind = kind_of(dst)  # refuse an unknown target or a bad scale before reading anything
    if scale is not None:
        check_scale(scale)
    got = read(existing(src))  # the film and what the reading could not carry over (a BVH import's notes)
    film, notes = got.value, got.notes
    factor, said = resolve_scale(film, scale, units)
    film = scaled_film(film, factor)
    if said:
        notes = [said, *notes]
    if out_kind == "film":
        # the film format names the figure ('default', a figure file by its path relative to
        # the new film) or embeds it (a capture's, an embedded one), as every save does
        dropped = save_output(film, dst)
        embedded = _first_lines(dst, 3)[-1:] == ["figure embedded"]
        message = (
            f"wrote {dst}: {plural(len(film), 'frame')} at {film.fps:g} fps, {plural(len(film.skeleton), 'joint')}"
            + (", figure embedded" if embedded else "")
        )
    elif out_kind == "bvh":
        dropped = save_output(film, dst)
        # --units converts to centimetres; --scale makes other lengths, which the message says
        message = export_message(dst, film, dropped, factor if scale is not None else 1.0)
    else:  # a figure file: the skeleton alone, in its initial orientation
        dropped = write(film, dst, comment=f"figure of {Path(src).name}")
        message = f"wrote {dst}: the figure of {src} ({plural(len(film.skeleton), 'joint')}; its motion is not part of a figure file)"
    return {
        "input": str(src),
        "output": str(dst),
        "kind": out_kind,
        "frames": len(film),
        "fps": film.fps,
        "scale": factor,
        "height_cm": film.skeleton.height,
        "joints": len(film.skeleton),
        "dropped": dropped,
        "notes": notes,
        "message": message,
    }


def _first_lines(path, n: int) -> list[str]:
    with open(path, encoding="utf-8") as f:
        return [f.readline().rstrip("\n") for _ in range(n)]


def run(args) -> int:
    # no input: the default figure that ships with the program (its joint.file), as every command reads it
    report = convert(DATA_DIR / "joint.file" if args.input is None else args.input, args.output, args.scale, args.units)
    if args.json:
        print_json(report)
        return 0
    print(report["message"])
    for n in report["notes"]:
        print(f"  note: {n}")
    return 0
