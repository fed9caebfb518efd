"""``aohm bench [TOPIC ...] [--json]``: speed figures with peers side by side where installed."""

from __future__ import annotations

import importlib

from aohm.bench import TOPICS, machine
from aohm.cli.output import print_json


def register(sub) -> None:
    p = sub.add_parser("bench", help="benchmarks (forward kinematics, IK, BVH, interpolation, rendering)")
    p.add_argument("topics", nargs="*", default=["all"], choices=[*TOPICS, "all"], metavar="TOPIC",
                   help=f"one or more of {', '.join(TOPICS)}, or all (default)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=run)


def run(args) -> int:
    topics = TOPICS if "all" in args.topics else args.topics
    results = []
    for t in topics:
        module = importlib.import_module(f"aohm.bench.{t}")  # every topic exists: a missing one is an error
        for r in module.run():
            results.append(r.as_dict())
            if not args.json:
                line = f"{r.name}: {r.value:.4g} {r.unit}"
                if r.peer:
                    pv = f"{r.peer_value:.4g}" if r.peer_value is not None else "n/a"
                    ratio = f"{r.ratio:.3g}×" if r.ratio is not None else "n/a"
                    line += f"   | {r.peer}: {pv} {r.unit}   ratio {ratio}"
                if r.target:
                    line += f"   [target {r.target}]"
                if r.note:
                    line += f"   ({r.note})"
                print(line, flush=True)
    if args.json:
        print_json({"machine": machine(), "results": results})
    return 0
