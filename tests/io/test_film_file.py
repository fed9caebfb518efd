import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm import FILMS_DIR
from aohm.errors import FormatError
from aohm.io.atomic import SaveError, write_atomic
from aohm.io.film import film_text, load_film, parse_film, save_film
from aohm.io.figure import default_skeleton
from aohm.model import Film


def random_film(seed, frames):
    sk = default_skeleton()
    rng = np.random.default_rng(seed)
    angles = sk.rest_state + rng.normal(0, 50, (frames, len(sk), 3))
    roots = rng.normal(0, 100, (frames, 3))
    keys = rng.random(frames) < 0.5
    return Film(sk, roots, angles, keys, fps=float(rng.choice([24, 25, 29.97, 60])))


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31), st.integers(1, 30))
def test_save_then_load_gives_identical_arrays(tmp_path_factory, seed, frames):
    film = random_film(seed, frames)
    path = tmp_path_factory.mktemp("films") / "f.film"
    save_film(film, path)
    back = load_film(path)
    assert np.array_equal(back.roots, film.roots) and np.array_equal(back.angles, film.angles)
    assert np.array_equal(back.keys, film.keys) and back.fps == film.fps
    assert back.skeleton.names == film.skeleton.names


def test_embedded_figure_round_trip(tmp_path):
    from aohm import DATA_DIR

    film = random_film(3, 4)
    path = tmp_path / "e.film"
    save_film(film, path, embed=(DATA_DIR / "joint.file").read_text())
    back = load_film(path)
    assert back.skeleton is not film.skeleton and back.skeleton.names == film.skeleton.names
    assert np.array_equal(back.angles, film.angles)
    again = tmp_path / "again.film"
    save_film(back, again)  # a film read with an embedded figure keeps it when saved plainly
    assert "figure embedded" in again.read_text() and load_film(again).skeleton.names == film.skeleton.names


def test_shipped_demo_film_loads():
    film = load_film(FILMS_DIR / "wave.film")
    assert len(film) >= 2 and film.keys.any()


def good_text():
    return film_text(random_film(1, 3))


def replace_line(text, n, new):
    lines = text.splitlines()
    lines[n - 1] = new
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    "line,new,part",
    [
        (1, "AOHM-FILM 9", "version"),
        (2, "fps -3", "fps"),
        (3, "figure nowhere/joint.file", "not found"),
        (4, "joints 2 WAIST NECK", "joints"),
        (5, "frames 1000000000000", "claims 1000000000000 frames"),
        (5, "frames 2", "says 2 frames"),
        (5, "frames lots", "expected the number"),
    ],
)
def test_bad_headers_name_the_line(line, new, part):
    with pytest.raises(FormatError) as e:
        parse_film(replace_line(good_text(), line, new), "x.film")
    assert part in e.value.message
    if "says" not in part:
        assert e.value.line == line


def frame_line(text, k):
    lines = text.splitlines()
    first = next(i for i, l in enumerate(lines) if l.startswith(("K ", "I ")))
    return first + k + 1, lines[first + k]


@pytest.mark.parametrize(
    "edit,part",
    [
        (lambda w: w[:-1], "found"),
        (lambda w: w + ["1"], "found"),
        (lambda w: w[:5] + ["abc"] + w[6:], "expected a number"),
        (lambda w: w[:5] + ["nan"] + w[6:], "NaN or infinite"),
        (lambda w: w[:5] + ["-inf"] + w[6:], "NaN or infinite"),
        (lambda w: ["X"] + w[1:], "flag"),
    ],
)
def test_bad_frame_lines_name_the_line(edit, part):
    text = good_text()
    n, line = frame_line(text, 1)
    with pytest.raises(FormatError) as e:
        parse_film(replace_line(text, n, " ".join(edit(line.split()))), "x.film")
    assert e.value.line == n and part in e.value.message


def test_a_failed_save_leaves_the_old_file_as_it_was(tmp_path, monkeypatch):
    path = tmp_path / "keep.film"
    save_film(random_film(1, 2), path)
    before = path.read_bytes()

    def boom(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(SaveError, match="No space left"):
        save_film(random_film(2, 5), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.film"]  # no temporary left behind


def test_saving_into_a_missing_folder_is_a_message(tmp_path):
    with pytest.raises(SaveError, match="cannot write"):
        write_atomic(tmp_path / "no" / "such" / "f.film", "x")


def test_a_saved_film_gets_the_usual_mode_or_keeps_the_old_one(tmp_path):
    old = os.umask(0o022)
    try:
        path = tmp_path / "new.film"
        save_film(random_film(1, 2), path)
        assert path.stat().st_mode & 0o777 == 0o644  # not mkstemp's private 0600
        path.chmod(0o640)
        save_film(random_film(2, 2), path)
        assert path.stat().st_mode & 0o777 == 0o640
    finally:
        os.umask(old)


def test_a_film_saved_elsewhere_still_finds_its_figure_file(tmp_path):
    from aohm.io.registry import load_any

    arm = Path(__file__).resolve().parents[1] / "data" / "arm" / "joint.file"
    film = load_any(arm)
    first = tmp_path / "a" / "one.film"
    first.parent.mkdir()
    save_film(film, first)
    assert "figure ../" in first.read_text()  # named relative to the film, not embedded
    moved = tmp_path / "b" / "c" / "two.film"
    moved.parent.mkdir(parents=True)
    save_film(load_film(first), moved)
    back = load_film(moved)
    assert back.skeleton.names == film.skeleton.names and np.array_equal(back.angles, film.angles)


def test_the_built_in_figure_is_named_default(tmp_path):
    from aohm import DATA_DIR
    from aohm.io.registry import load_any

    path = tmp_path / "d.film"
    save_film(load_any(DATA_DIR / "joint.file"), path)
    assert "figure default" in path.read_text()
