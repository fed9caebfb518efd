"""``aohm demo [NAME] [-o OUT]``: the shipped examples listed, or one copied here byte for byte;
the installation is never written, a wrong suffix or name is one line and exit 2."""

from __future__ import annotations

import aohm
from aohm.cli import main


def test_the_list_names_every_demo_with_its_file(capsys):
    assert main(["demo"]) == 0
    rows = [line.split() for line in capsys.readouterr().out.splitlines()]
    assert [r[0] for r in rows] == aohm.demo_names() and ["capture", "capture.bvh"] in rows


def test_a_demo_is_copied_here_exactly(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shipped = aohm.demo_film("capture").read_bytes()
    assert main(["demo", "capture"]) == 0 and (tmp_path / "capture.bvh").read_bytes() == shipped
    assert main(["demo", "wave", "-o", "mine.film"]) == 0
    assert (tmp_path / "mine.film").read_bytes() == aohm.demo_film("wave").read_bytes()
    assert capsys.readouterr().out.splitlines()[-1] == "wrote mine.film: the demo wave, copied from the program"
    assert aohm.demo_film("capture").read_bytes() == shipped  # the installation unchanged


def test_a_wrong_suffix_or_name_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["demo", "wave", "-o", "wave.bvh"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "aohm: wave.bvh: the demo wave is a .film file; name OUT with that suffix (aohm convert changes the format)"
    ]
    assert main(["demo", "nope"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no demo film called 'nope'" in err[0] and "capture" in err[0]
    assert not list(tmp_path.iterdir())
