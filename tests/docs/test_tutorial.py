"""docs/tutorial.md's pictures are drawn by its own commands (scripts/tutorial_pictures.py), on
every run of the suite: a command that stops working, or a picture no command draws, fails here."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("tutorial_pictures", ROOT / "scripts" / "tutorial_pictures.py")
tutorial = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tutorial)
TEXT = tutorial.TUTORIAL.read_text(encoding="utf-8")


def test_the_tutorial_covers_the_first_ten_minutes():
    # pose, key, menu command, INTER-POL, play, save, render a GIF, each with its command
    for words in (
        "aohm position",
        "SAVE-FRAME",
        "DO-COM",
        "--command STEP-RIGHT",
        "INTER-POL",
        "aohm interpolate",
        "ANIMATE",
        "SAVE-FILM",
        ".gif",
    ):
        assert words in TEXT, words
    assert "docs/tutorial.md" in (ROOT / "README.md").read_text()


def test_the_shipped_pictures_are_the_ones_the_page_shows():
    shown = set(tutorial.pictures(TEXT))
    assert shown and shown == {p.name for p in tutorial.PICTURES.iterdir()}


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tutorial")
    done = tutorial.run(folder, TEXT)
    (folder / "printed.txt").write_text("".join(r.stdout for r in done), encoding="utf-8")
    return folder


def test_every_picture_is_drawn_by_the_tutorial_s_commands(drawn):
    from PIL import Image

    for name in tutorial.pictures(TEXT):
        with Image.open(drawn / name) as img:
            pixels = np.asarray(img.convert("RGB"))
        assert pixels.shape[0] > 100 and pixels.shape[1] > 100, name
        assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 8, f"{name} is blank"


def test_the_gif_has_every_frame_of_the_film(drawn):
    from PIL import Image

    from aohm.io.film import load_film

    with Image.open(drawn / "first.gif") as gif:
        assert gif.n_frames == len(load_film(drawn / "first.film")) > 3


def test_step_right_does_what_the_page_says(drawn):
    # frame 2 of the tutorial's film is frame 1 (the raised hand) with STEP-RIGHT applied
    from aohm.io.film import load_film
    from aohm.kinematics.fk import forward_pose, named_positions

    film = load_film(drawn / "first.film")
    keys = film.key_numbers
    raised, stepped = (
        named_positions(film.skeleton, forward_pose(film.skeleton, film.load_frame(k))) for k in keys[:2]
    )
    assert "lifts its right knee" in TEXT and "keeping\nthe raised hand" not in TEXT
    assert raised["RWRIST"][1] > raised["NECK"][1]  # the hand was above the head ...
    assert stepped["RWRIST"][1] < stepped["RSHOULDER"][1]  # ... and comes down
    assert stepped["RKNEE"][1] > stepped["LKNEE"][1] + 10  # the right knee is lifted
    assert np.allclose(film.load_frame(keys[1]).root, film.load_frame(keys[0]).root)  # the body stays


def test_what_the_inter_pol_step_quotes_is_what_the_commands_print(drawn):
    import re

    section = TEXT.split("## 4. INTER-POL", 1)[1].split("\n## ", 1)[0]
    quoted = re.findall(r'\("([^"]+)"', section)
    assert len(quoted) == 3, quoted
    printed = (drawn / "printed.txt").read_text(encoding="utf-8").splitlines()
    for phrase in quoted:
        assert any(phrase in line for line in printed), (phrase, printed)


def test_what_the_save_step_says_info_lists_is_what_info_prints(drawn, capsys):
    # "which lists the 27 frames, the key-frames 1, 14, 27 and the joints of the figure"
    import json
    import re

    from aohm.cli import main

    said = re.search(r"which lists the (\d+) frames, the key-frames ([\d, ]+) and the joints", TEXT)
    assert said, "the save step no longer says what aohm info lists"
    frames, keys = int(said[1]), [int(k) for k in said[2].replace(",", " ").split()]
    assert main(["info", str(drawn / "first.film"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["frames"] == frames and info["keys"] == keys
    assert [j["name"] for j in info["joints"]][:1] == ["WAIST"] and len(info["joints"]) == 18
