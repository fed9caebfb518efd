"""The command guides a newcomer: unknown subcommands, --list without a film, one wording for
a missing file, plurals and numbers rounded for people (issue 16)."""

import pytest

from aohm.cli import SUBCOMMANDS, main


def run_cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("word, meant", [("rendr", "render"), ("intrpolate", "interpolate"),
                                         ("Info", "info"), ("aply", "apply")])
def test_a_misspelt_subcommand_is_named_with_the_command_meant(capsys, word, meant):
    code, out, err = run_cli(capsys, word, "films/wave.film")
    assert code == 2 and out == ""
    assert err.strip() == f"aohm: unknown command '{word}' (did you mean {meant}?)"


def test_a_word_like_no_command_lists_the_commands(capsys):
    code, _, err = run_cli(capsys, "xyzzy")
    assert code == 2 and err.startswith("aohm: unknown command 'xyzzy'")
    assert all(c in err for c in SUBCOMMANDS) and len(err.strip().splitlines()) == 1


def test_an_existing_file_named_like_a_command_still_opens_as_a_film(tmp_path, monkeypatch, capsys):
    # 'aohm rendr' with a file called rendr here means that file, not a misspelt command
    monkeypatch.chdir(tmp_path)
    (tmp_path / "rendr").write_text("not a film\n")
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.delenv("QT_QPA_PLATFORM", raising=False)
    code, _, err = run_cli(capsys, "rendr")
    assert code == 2 and "unknown command" not in err and "no display" in err
