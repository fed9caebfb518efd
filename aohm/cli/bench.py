"""``aohm bench [TOPIC ...] [--json]``: speed figures with peers side by side where installed.

Each line starts with ✓ or ✗ when the figure has a target (✓ met, ✗ missed, ? a target the
figure cannot be judged against); work that could not run reads "skipped: reason". The command
exits 0 either way: a benchmark measures, it does not gate (tests do)."""

from __future__ import annotations

import importlib

from aohm.cli.output import number, plural, print_json

#: The topics of ``aohm.bench.TOPICS``, written out so that building the command's parser imports
#: no benchmark code (tests/cli/test_start.py keeps the two equal).
TOPICS = (
    "fk",
    "ik",
    "bvh",
    "interp",
    "motion",
    "fidelity",
    "render",
    "ui",
    "staples",
    "reduce",
    "live",
    "reliability",
    "start",
)


def register(sub) -> None:
    p = sub.add_parser("bench", help="benchmarks (forward kinematics, IK, BVH, interpolation, rendering)")
    # the default is the word, not a list: argparse (3.11) checks a '*' positional's default
    # against the choices as one value, and a list is no choice ('aohm bench' alone failed)
    p.add_argument(
        "topics",
        nargs="*",
        default="all",
        choices=[*TOPICS, "all"],
        metavar="TOPIC",
        help=f"one or more of {', '.join(TOPICS)}, or all (default)",
    )
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=run)


def chosen_topics(args) -> tuple[str, ...]:
    """The topics to run, in TOPICS order for 'all'."""
    words = [args.topics] if isinstance(args.topics, str) else list(args.topics)
    return tuple(TOPICS) if "all" in words else tuple(dict.fromkeys(words))


def run(args) -> int:
    from aohm.bench import machine  # deferred: only this command measures

    topics = chosen_topics(args)
    results = []
    for t in topics:
        module = importlib.import_module(f"aohm.bench.{t}")  # every topic exists: a missing one is an error
        for r in module.run():
            results.append(r)
            if not args.json:
                print(line(r), flush=True)
    if args.json:
        print_json({"machine": machine(), "results": [r.as_dict() for r in results]})
    else:
        print(tally(results))
    return 0


MARKS = {True: "✓", False: "✗", None: "?"}


def line(r) -> str:
    """One figure as people read it: mark, name, value, target, peer, note."""
    if r.skipped:
        return f"- {r.name}: skipped: {r.skipped}"
    mark = MARKS[r.met] if r.target else " "
    text = f"{mark} {r.name}: {number(r.value, 4)} {r.unit}"
    if r.median is not None:  # a timed figure: the fastest run is judged, the median shows the noise
        text += f" (fastest; median {number(r.median, 4)}, {spread_words(r.spread)})"
    if r.target:
        text += f"   (target {r.target}{': missed' if r.met is False else ''})"
    if r.peer:
        pv = f"{number(r.peer_value, 4)} {r.unit}" if r.peer_value is not None else "n/a"
        if r.peer_median is not None:
            pv += f" (median {number(r.peer_median, 4)})"
        text += f"   | {r.peer}: {pv}" + (f", ratio {number(r.ratio, 3)}×" if r.ratio is not None else "")
    if r.note:
        text += f"   ({r.note})"
    return text


def spread_words(spread: float | None) -> str:
    """'spread 7 %': how much slower the median run was than the fastest."""
    return "spread n/a" if spread is None else f"spread {spread * 100:.0f} %"


def tally(results) -> str:
    judged = [r.met for r in results if r.target and not r.skipped]
    parts = [f"{judged.count(True)} met", f"{judged.count(False)} missed"]
    if judged.count(None):
        parts.append(f"{judged.count(None)} not judged")
    skipped = sum(1 for r in results if r.skipped)
    return f"{plural(len(results), 'figure')}; targets: {', '.join(parts)}" + (
        f"; {skipped} skipped" if skipped else ""
    )
