"""The demo films in films/: each loads, each passes ``aohm check``, and the staples'
films have key-frames and inbetweens."""

from pathlib import Path

import pytest

from aohm.cli import main
from aohm.io.film import load_film

FILMS = Path(__file__).resolve().parents[1] / "films"
STAPLES = ["wave-left.film", "wave-both.film", "march.film", "pasted-pose.film", "reach-envelope.film"]


@pytest.mark.parametrize("path", sorted(FILMS.glob("*.film")), ids=lambda p: p.name)
def test_every_demo_film_passes_check(path, capsys):
    assert main(["check", str(path)]) == 0, capsys.readouterr().out


@pytest.mark.parametrize("name", STAPLES)
def test_the_staples_films_have_keys_and_inbetweens(name):
    film = load_film(FILMS / name)
    assert 2 <= film.keys.sum() < len(film)
