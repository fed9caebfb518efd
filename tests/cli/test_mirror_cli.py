"""``aohm mirror``: every frame or one, a side onto the other, refusals with nothing written."""

import numpy as np

from aohm import DATA_DIR
from aohm.cli import main
from aohm.io.film import load_film, save_film
from aohm.io.figure import default_skeleton
from aohm.kinematics.fk import forward
from aohm.model.film import Film
from aohm.model.mirror import symmetry_of
from aohm.model.pose import random_in_limit_states

FILMS = DATA_DIR.parent / "films"


def a_film(tmp_path, frames=4):
    sk = default_skeleton()
    rng = np.random.default_rng(3)
    film = Film(sk, rng.uniform(-20, 20, (frames, 3)) + [0, 100, 0], random_in_limit_states(sk, frames, rng))
    path = tmp_path / "in.film"
    save_film(film, path)
    return film, path


def test_mirror_every_frame_reflects_the_film(tmp_path, capsys):
    film, path = a_film(tmp_path)
    out = tmp_path / "out.film"
    assert main(["mirror", str(path), "-o", str(out)]) == 0
    got = load_film(out)
    sk = film.skeleton
    sym = symmetry_of(sk)
    a = forward(sk, film.roots, film.angles).positions
    b = forward(sk, got.roots, got.angles).positions
    assert np.abs(b[:, sym.partner] - a * [-1, 1, 1]).max() < 1e-9
    assert "4 frames mirrored" in capsys.readouterr().out


def test_mirror_one_frame_keeps_the_others(tmp_path):
    film, path = a_film(tmp_path)
    out = tmp_path / "out.film"
    assert main(["mirror", str(path), "--frame", "2", "--side", "right", "-o", str(out)]) == 0
    got = load_film(out)
    same = [0, 2, 3]
    assert np.array_equal(got.angles[same], film.angles[same])
    assert not np.array_equal(got.angles[1], film.angles[1])
    assert np.array_equal(got.roots, film.roots)  # one side onto the other moves no body


def test_a_figure_without_pairs_is_a_one_line_refusal(tmp_path, capsys):
    out = tmp_path / "out.film"
    code = main(["mirror", str(DATA_DIR.parent / "tests" / "data" / "arm" / "joint.file"), "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "no left/right pairs" in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_bad_frame_number_writes_nothing(tmp_path, capsys):
    _, path = a_film(tmp_path)
    out = tmp_path / "out.film"
    assert main(["mirror", str(path), "--frame", "9", "-o", str(out)]) == 2
    assert "frame 9" in capsys.readouterr().err and not out.exists()
