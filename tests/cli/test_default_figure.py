"""Every command that reads a figure or a film falls back, given none, to the default figure that
ships with the program, read as ``aohm info`` reads it: the same output as naming the packaged
joint.file, from an empty folder (as a wheel's user has)."""

from __future__ import annotations

import pytest

from aohm import DATA_DIR
from aohm.cli import main
from aohm.io.registry import load_any

FIGURE = str(DATA_DIR / "joint.file")

# (arguments without the film, where the film goes: index in the list)
COMMANDS = [
    (["info"], 1),
    (["pose", "--frame", "1"], 1),
    (["pose", "--json"], 1),
    (["check"], 1),
    (["envelope", "--joint", "RWRIST", "--json"], 1),
    (["position", "--joint", "RWRIST", "--goal", "-30", "120", "20", "--json"], 1),
    (["apply", "--list"], 1),
]


def run(capsys, args):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("args, at", COMMANDS, ids=[" ".join(a) for a, _ in COMMANDS])
def test_no_film_means_the_packaged_default_figure(capsys, tmp_path, monkeypatch, args, at):
    monkeypatch.chdir(tmp_path)
    alone = run(capsys, args)
    named = run(capsys, args[:at] + [FIGURE] + args[at:])
    assert alone[0] == named[0] and alone[0] in (0, 3), alone[2]
    if args[0] == "info":  # names what it read: the packaged file itself
        assert alone[1] == named[1]
    elif args[0] == "check":  # names what it read, in words when it was not given
        assert alone[1].splitlines()[1:] == named[1].splitlines()[1:]
        assert alone[1].splitlines()[0] == "the default figure:"
    else:
        assert alone[1] == named[1] and alone[1]


@pytest.mark.parametrize(
    "args",
    [
        ["apply", "--command", "STEP-RIGHT", "--append", "-o", "{out}"],
        ["mirror", "-o", "{out}"],
        ["apply", "--command", "STEP-RIGHT", "--append", "-o", "{out}", "--json"],
        ["convert", "{out}"],
        ["convert", "{out}.bvh"],
        ["reduce", "{out}", "--tolerance", "1"],
    ],
)
def test_a_film_written_from_the_default_figure_is_the_one_written_from_its_file(capsys, tmp_path, monkeypatch, args):
    monkeypatch.chdir(tmp_path)
    alone = [a.replace("{out}", "alone.film") for a in args]
    named = [a.replace("{out}", "named.film") for a in args]
    assert run(capsys, alone)[0] == 0
    assert run(capsys, named[:1] + [FIGURE] + named[1:])[0] == 0
    suffix = ".film.bvh" if args[1:2] == ["{out}.bvh"] else ".film"
    a, b = load_any(tmp_path / f"alone{suffix}"), load_any(tmp_path / f"named{suffix}")
    assert len(a) == len(b) and (a.angles == b.angles).all() and (a.roots == b.roots).all()


def test_interpolate_without_a_film_reads_the_default_figure_and_says_it_has_one_key(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    alone = run(capsys, ["interpolate", "--inbetweens", "5", "-o", "x.film"])
    named = run(capsys, ["interpolate", FIGURE, "--inbetweens", "5", "-o", "x.film"])
    assert alone == named and alone[0] == 2
    assert alone[2] == "aohm: inbetweening needs at least two key-frames; the film has 1\n"
    assert not (tmp_path / "x.film").exists()


def test_the_help_of_each_such_command_names_the_packaged_default(capsys):
    for command in (
        "pose",
        "check",
        "envelope",
        "mirror",
        "render",
        "apply",
        "position",
        "info",
        "convert",
        "reduce",
        "interpolate",
    ):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        out = " ".join(capsys.readouterr().out.split())
        assert "default figure" in out, command
    with pytest.raises(SystemExit):
        main(["apply", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "data/m-com.file" not in out and "ships with the program" in out
