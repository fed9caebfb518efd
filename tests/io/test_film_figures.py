"""How a saved film names or embeds its figure: boxes, display names, awkward paths, 0 frames."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.errors import FormatError
from aohm.policy import MAX_ANGLE, MAX_COORDINATE
from aohm.io.figure import default_skeleton, load_skeleton
from aohm.io.film import film_text, load_film, parse_film, save_film
from aohm.model import Film
from aohm.model.skeleton import Skeleton

ARM = Path(__file__).resolve().parents[1] / "data" / "arm" / "joint.file"


def test_an_embedded_figure_keeps_its_segment_boxes_and_display_names(tmp_path):
    sk = default_skeleton()
    assert any(s.display_name for s in sk.specs)
    film = Film.single(sk, figure="embedded")
    path = tmp_path / "e.film"
    save_film(film, path)
    back = load_film(path)
    assert back.figure == "embedded"
    assert np.array_equal(back.skeleton.segment_shapes, sk.segment_shapes)
    assert back.skeleton.display_names == sk.display_names


def test_an_embedded_figure_without_display_names_writes_no_name_block(tmp_path):
    sk = default_skeleton()
    plain = Skeleton([replace(s, display_name=None) for s in sk.specs])
    path = tmp_path / "p.film"
    save_film(Film.single(plain, figure="embedded"), path)
    assert "begin joint.name" not in path.read_text()
    assert load_film(path).skeleton.display_names == plain.names


@pytest.mark.parametrize("folder", ["my figures", "take#2", "tab\tbed"])
def test_a_figure_path_with_a_space_or_hash_still_loads(tmp_path, folder):
    d = tmp_path / folder
    d.mkdir()
    fig = d / "joint.file"
    fig.write_text(ARM.read_text())
    film = Film.single(load_skeleton(fig), figure=str(fig))
    path = tmp_path / "f.film"
    save_film(film, path)
    back = load_film(path)
    assert back.skeleton.names == film.skeleton.names and np.array_equal(back.angles, film.angles)


def test_a_zero_frame_film_saves_and_loads(tmp_path):
    sk = default_skeleton()
    film = Film(sk, np.zeros((0, 3)), np.zeros((0, len(sk), 3)), np.zeros(0, bool))
    text = film_text(film)
    assert "frames 0" in text
    path = tmp_path / "z.film"
    save_film(film, path)
    assert len(load_film(path)) == 0


@pytest.mark.parametrize("line,new", [(4, None), (5, "frames \u00b2")])
def test_superscript_digits_are_a_format_error(line, new):
    text = film_text(Film.single(default_skeleton()))
    lines = text.splitlines()
    if new is None:
        words = lines[3].split()
        new = " ".join(["joints", "\u00b9\u2078"] + words[2:])
    lines[line - 1] = new
    with pytest.raises(FormatError) as e:
        parse_film("\n".join(lines) + "\n", "x.film")
    assert e.value.line == line


def test_a_missing_figure_file_is_not_replaced_by_the_built_in_one(tmp_path):
    text = film_text(Film.single(default_skeleton()), figure_ref="joint.file")
    path = tmp_path / "f.film"
    path.write_text(text)  # no joint.file beside it: data/joint.file must not stand in
    with pytest.raises(FormatError) as e:
        load_film(path)
    assert "not found" in e.value.message and e.value.line == 3


def test_a_named_figure_only_takes_its_own_seg_file(tmp_path):
    (tmp_path / "other.file").write_text(ARM.read_text())
    first = ARM.read_text().split("joint ", 2)[1].split()[0]
    (tmp_path / "seg.file").write_text(f"{first} 7 9\n")
    assert not np.array_equal(load_skeleton(tmp_path / "other.file").segment_shapes[0], [7, 9])
    (tmp_path / "joint.file").write_text(ARM.read_text())
    assert np.array_equal(load_skeleton(tmp_path / "joint.file").segment_shapes[0], [7, 9])
    (tmp_path / "other.seg").write_text(f"{first} 3 4\n")
    assert np.array_equal(load_skeleton(tmp_path / "other.file").segment_shapes[0], [3, 4])


def test_the_registry_passes_progress_to_every_format(tmp_path):
    from aohm import DATA_DIR
    from aohm.io.registry import load_any, save_any

    seen = []
    film = load_any(DATA_DIR / "joint.file", progress=seen.append)
    for name in ("p.film", "p.bvh"):
        save_any(film, tmp_path / name, progress=seen.append)
        assert len(load_any(tmp_path / name, progress=seen.append)) == 1
    assert seen  # the BVH reader and writer report; the others accept the argument


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.floats(-MAX_COORDINATE, MAX_COORDINATE), min_size=3 * 2, max_size=3 * 2),
    st.lists(st.floats(-MAX_ANGLE, MAX_ANGLE), min_size=54 * 2, max_size=54 * 2),
    st.lists(st.booleans(), min_size=2, max_size=2),
)
def test_any_finite_numbers_come_back_bit_for_bit(roots, angles, keys):
    """Any numbers within the one limit (aohm.io.bounds; beyond it the reader refuses them)."""
    sk = default_skeleton()
    film = Film(sk, np.array(roots).reshape(2, 3), np.array(angles).reshape(2, len(sk), 3), np.array(keys))
    back = parse_film(film_text(film))
    assert back.roots.tobytes() == film.roots.tobytes() and back.angles.tobytes() == film.angles.tobytes()
    assert np.array_equal(back.keys, film.keys)


def test_hand_edited_frame_lines_read_as_written():
    sk = default_skeleton()
    film = Film(
        sk, np.array([[1.5, 2.0, -0.0], [4.0, 5.0, 6.0]]), np.tile(sk.rest_state, (2, 1, 1)), np.array([True, False])
    )
    text = film_text(film)
    assert "\nK 1.5 2 -0 " in text  # fmt_number's form: no '.0', the sign of zero kept
    edited = text.replace("K 1.5 2 -0 ", "  K\t1.5   2.0 -0.0 ").replace("\nI ", "\n\nI  ") + "# done\n"
    back = parse_film(edited)
    assert back.roots.tobytes() == film.roots.tobytes() and np.array_equal(back.angles, film.angles)
    assert back.keys.tolist() == [True, False]
