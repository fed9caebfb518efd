"""Help that teaches: every subcommand's --help opens with a one-line description and ends with
an example that runs as written in an empty folder; a misspelt option gets the subcommand's own
usage and the option meant."""

from __future__ import annotations

import shlex

import pytest

from aohm.cli import SUBCOMMANDS, main
from aohm.cli.examples import EXAMPLES, NOT_RUN


def help_of(capsys, command) -> str:
    with pytest.raises(SystemExit) as e:
        main([command, "--help"])
    assert e.value.code == 0
    return capsys.readouterr().out


@pytest.mark.parametrize("command", SUBCOMMANDS)
def test_every_subcommand_has_a_description_and_its_example(capsys, command):
    text = help_of(capsys, command)
    paragraphs = text.split("\n\n")
    assert paragraphs[0].startswith(f"usage: aohm {command}")
    assert paragraphs[1].strip() and not paragraphs[1].startswith(("positional", "options"))  # the description
    shown = text.rsplit("example", 1)[1].splitlines()[1:]
    assert [line.strip() for line in shown if line.strip()] == list(EXAMPLES[command])


@pytest.mark.parametrize("command", [c for c in SUBCOMMANDS if c not in NOT_RUN])
def test_every_example_runs_as_written_in_an_empty_folder(capsys, tmp_path, monkeypatch, command):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    for line in EXAMPLES[command]:
        words = shlex.split(line)
        assert words[0] == "aohm"
        assert main(words[1:]) == 0, (line, capsys.readouterr().err)
    capsys.readouterr()


def test_the_examples_not_run_here_are_at_least_well_formed(capsys):
    # the editor and the benchmarks: their arguments parse (the editor's --demo names a demo)
    from aohm import demo_names

    for line in EXAMPLES["gui"]:
        assert shlex.split(line)[2:] == ["--demo", shlex.split(line)[3]] and shlex.split(line)[3] in demo_names()
    for line in EXAMPLES["bench"]:
        with pytest.raises(SystemExit) as e:
            main([*shlex.split(line)[1:], "--help"])
        assert e.value.code == 0
    capsys.readouterr()


@pytest.mark.parametrize(
    "args, wrong, meant",
    [
        (["render", "films/wave.film", "-o", "x.png", "--veiw", "front"], "--veiw", "--view"),
        (["walk", "--stpes", "3", "-o", "w.film"], "--stpes", "--steps"),
        (["check", "films/wave.film", "--tolerence=2"], "--tolerence", "--tolerance"),
    ],
)
def test_a_misspelt_option_is_named_with_the_subcommand_s_usage(capsys, args, wrong, meant):
    with pytest.raises(SystemExit) as e:
        main(args)
    err = capsys.readouterr().err
    assert e.value.code == 2
    assert err.startswith(f"usage: aohm {args[0]} ")
    last = err.strip().splitlines()[-1]
    assert last.startswith(f"aohm: unknown option '{wrong}' (did you mean {meant}")


def test_an_extra_word_is_said_with_the_subcommand_s_usage(capsys):
    with pytest.raises(SystemExit):
        main(["render", "films/wave.film", "-o", "x.png", "front"])
    err = capsys.readouterr().err
    assert err.startswith("usage: aohm render ") and err.strip().endswith("aohm: unrecognized arguments: front")
