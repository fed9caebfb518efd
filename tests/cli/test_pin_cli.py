"""``aohm pin``: pin, list, remove; bad input is one line and exit 2, out of reach exit 3."""

from __future__ import annotations

import json

import pytest

from aohm.cli import main


@pytest.fixture
def wave(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["demo", "wave", "-o", "wave.film"]) == 0
    return tmp_path / "wave.film"


def test_pin_list_check_and_remove(wave, capsys):
    assert main(["pin", str(wave), "--joint", "LWRIST", "--frames", "2", "4", "--blend", "1", "-o", "p.film"]) == 0
    capsys.readouterr()
    assert main(["pin", "p.film", "--list", "--json"]) == 0
    [row] = json.loads(capsys.readouterr().out)["pins"]
    assert row["joint"] == "LWRIST" and row["frames"] == [2, 4] and row["not_held"] == []
    assert main(["check", "p.film"]) == 0
    assert "1 of 1 held" in capsys.readouterr().out
    assert main(["pin", "p.film", "--remove", "LWRIST", "-o", "q.film"]) == 0
    assert "begin pins" not in (wave.parent / "q.film").read_text()


def test_check_reports_a_pin_not_held(wave, capsys):
    assert main(["pin", str(wave), "--joint", "LWRIST", "--frames", "1", "5", "-o", "p.film"]) == 0
    lines = (wave.parent / "p.film").read_text().splitlines()
    at = lines.index("begin pins") + 1
    lines[at] = "LWRIST 1 5 at 0 300 0"  # a point no arm reaches, written by another program
    (wave.parent / "bad.film").write_text("\n".join(lines) + "\n")
    capsys.readouterr()
    assert main(["check", "bad.film", "--json"]) == 1
    [m] = json.loads(capsys.readouterr().out)["pins"]
    assert (m["joint"], m["first"], m["last"]) == ("LWRIST", 1, 5) and m["worst_cm"] > 100


@pytest.mark.parametrize(
    "args, code, says",
    [
        (["--joint", "NOSE", "--frames", "1", "3"], 2, "no joint"),
        (["--joint", "LWRIST", "--frames", "1", "9"], 2, "outside the film"),
        (["--joint", "LWRIST", "--frames", "3", "1"], 2, "outside the film"),
        (["--joint", "LWRIST", "--frames", "1", "3", "--blend", "-2"], 2, "blend"),
        (["--joint", "LWRIST", "--frames", "1", "3", "--at", "0", "nan", "0"], 2, "finite"),
        (["--remove", "RWRIST"], 2, "no pin"),
        (["--joint", "LWRIST", "--frames", "1", "3", "--at", "0", "400", "0"], 3, "cm short"),
    ],
)
def test_bad_input_is_one_line_and_nothing_written(wave, capsys, args, code, says):
    assert main(["pin", str(wave), *args, "-o", "out.film"]) == code
    err = capsys.readouterr().err.strip()
    assert says in err and len(err.splitlines()) == 1
    assert not (wave.parent / "out.film").exists()


def test_info_lists_pins_and_releases(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["walk", "--steps", "2", "--keys-only", "-o", "k.film"]) == 0
    assert main(["interpolate", "k.film", "-o", "w.film"]) == 0
    capsys.readouterr()
    assert main(["pin", "w.film", "--list", "--json"]) == 0
    auto = json.loads(capsys.readouterr().out)["automatic_contacts"]
    first = auto[0]
    assert (
        main(["pin", "w.film", "--release", first["joint"], "--frames", *map(str, first["frames"]), "-o", "r.film"])
        == 0
    )
    assert main(["pin", "r.film", "--joint", "RWRIST", "--frames", "1", "3", "-o", "r.film"]) == 0
    capsys.readouterr()
    assert main(["info", "r.film"]) == 0
    out = capsys.readouterr().out
    assert f"contact of {first['joint']} released" in out and "pin RWRIST: frames 1-3" in out
    assert main(["info", "r.film", "--json"]) == 0
    pins = json.loads(capsys.readouterr().out)["pins"]
    assert [p["release"] for p in pins] == [True, False]


def test_reducing_the_keys_of_a_pinned_film_keeps_its_pins_held(wave, capsys):
    assert main(["walk", "--steps", "2", "-o", "w.film"]) == 0
    assert (
        main(
            [
                "pin",
                "w.film",
                "--joint",
                "RWRIST",
                "--frames",
                "3",
                "8",
                "--at",
                "-20",
                "95",
                "25",
                "--blend",
                "2",
                "-o",
                "p.film",
            ]
        )
        == 0
    )
    capsys.readouterr()
    assert main(["pin", "p.film", "--list", "--json"]) == 0
    [was] = json.loads(capsys.readouterr().out)["pins"]
    assert main(["reduce", "p.film", "r.film", "--tolerance", "1"]) == 0
    capsys.readouterr()
    assert main(["pin", "r.film", "--list", "--json"]) == 0
    [pin] = json.loads(capsys.readouterr().out)["pins"]
    assert pin["joint"] == "RWRIST" and pin["frames"] == [3, 8]
    assert [m["frames"] for m in pin["not_held"]] == [m["frames"] for m in was["not_held"]]  # held as before
