"""An example for every subcommand, shown at the end of its ``--help``.

Each example runs as written in an empty folder, a wheel's included: the commands that need a
film first make one (the packaged default figure, WALK, a demo film), so a reader can paste the
lines one after another. tests/cli/test_help.py runs them.
"""

from __future__ import annotations

#: The lines of each subcommand's example, in the order they run.
EXAMPLES: dict[str, tuple[str, ...]] = {
    "gui": ("aohm gui --demo wave", "aohm gui --demo capture"),
    "info": ("aohm info", "aohm info --json"),
    "pose": ("aohm pose --frame 1",),
    "position": ("aohm position --joint RWRIST --goal -40 185 10 -o raised.film",),
    "apply": ("aohm apply --list", "aohm apply --command STEP-RIGHT --append -o steps.film"),
    "walk": ("aohm walk --steps 4 --step-length 60 --cadence 100 -o walk.film",),
    "interpolate": ("aohm walk --keys-only -o keys.film", "aohm interpolate keys.film --inbetweens 5 -o walk.film"),
    "key": (
        "aohm walk --keys-only -o keys.film",
        "aohm interpolate keys.film --inbetweens 5 -o walk.film",
        "aohm key walk.film --frame 4 --joints RELBOW,RWRIST -o walk.film",
        "aohm info walk.film --json",
    ),
    "layers": (
        "aohm walk -o w.film",
        "aohm apply w.film -c RAISE-ARMS --range 20 40 --layer arms -o w.film",
        "aohm layers w.film",
        "aohm layers w.film --weight arms 0.5 -o w.film",
    ),
    "pin": (
        "aohm demo wave -o wave.film",
        "aohm pin wave.film --joint LWRIST --frames 2 4 --blend 1 -o pinned.film",
        "aohm pin pinned.film --list",
        "aohm check pinned.film",
    ),
    "bake": ("aohm walk -o walk.film", "aohm bake walk.film -o dense.film"),
    "check": ("aohm walk -o walk.film", "aohm check walk.film"),
    "com": ("aohm com", "aohm demo jump -o jump.film", "aohm com jump.film --json"),
    "fly": (
        "aohm demo jump -o jump.film",
        "aohm fly jump.film -o flown.film",
        "aohm fly jump.film -o kept.film --keep-keys",
    ),
    "convert": ("aohm convert figure.bvh", "aohm walk -o walk.film", "aohm convert walk.film walk.bvh"),
    "render": ("aohm walk -o walk.film", "aohm render walk.film -o walk.gif --view side --size 320x240"),
    "mirror": ("aohm apply --command STEP-RIGHT -o step.film", "aohm mirror step.film -o mirrored.film"),
    "envelope": ("aohm envelope --joint RWRIST",),
    "reduce": ("aohm walk -o walk.film", "aohm reduce walk.film fewer.film --tolerance 1"),
    "demo": ("aohm demo", "aohm demo capture -o capture.bvh"),
    "bench": ("aohm bench fk", "aohm bench start", "aohm bench all --json"),
}

#: Examples the suite does not run: the editor waits for a person, the benchmarks take minutes.
NOT_RUN = ("gui", "bench")


def epilog(name: str) -> str | None:
    lines = EXAMPLES.get(name)
    if not lines:
        return None
    heading = "example:" if len(lines) == 1 else "examples:"
    return heading + "\n" + "\n".join(f"  {line}" for line in lines)
