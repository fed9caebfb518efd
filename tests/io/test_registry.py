"""The registry (aohm/io/registry.py): every file format read and written through one interface,
with notes from the readers and what the writers dropped."""

from __future__ import annotations

import importlib
from pathlib import Path

import numpy as np
import pytest

from aohm import DATA_DIR
from aohm.cli import main
from aohm.errors import FormatError
from aohm.io import raster
from aohm.io.bvh import read_bvh
from aohm.io.figure import default_skeleton, load_skeleton
from aohm.io.header import Header
from aohm.io.registry import FILE_FORMATS, RASTER_SUFFIXES, Read, kind_of, load_any, read, save_any, write
from aohm.model.film import Film

BVH = Path(__file__).resolve().parent / "data" / "bvh"

PATHS = """AOHM-PATH 1
path LANKLE from 1 to 11
    start  tangent   0 40 60
    point  9 14 25   tangent 0 0 60
    end    tangent   0 -40 60
"""


@pytest.mark.parametrize("fmt", FILE_FORMATS, ids=lambda f: f.kind)
def test_every_format_names_a_reader_and_a_writer_that_exist(fmt):
    for spec in (fmt.reader, fmt.writer):
        module, name = spec.split(":")
        assert module.startswith("aohm.io.")  # every format lives under aohm/io
        assert callable(getattr(importlib.import_module(module), name))


def test_suffixes_choose_one_format_each():
    suffixes = [s for f in FILE_FORMATS for s in f.suffixes]
    assert len(suffixes) == len(set(suffixes))
    assert raster.RASTER_SUFFIXES == RASTER_SUFFIXES == (".png", ".gif", ".mp4")


def test_the_versioned_text_formats_declare_their_header_once():
    from aohm.io import figure, film, mcom, path_file

    headers = [film.FILM_HEADER, figure.FIGURE_HEADER, mcom.MCOM_HEADER, path_file.PATH_HEADER, raster.RASTER_HEADER]
    assert all(isinstance(h, Header) for h in headers)
    assert len({h.magic for h in headers}) == len(headers)


def test_a_bvh_import_says_its_notes_through_read():
    src = BVH / "two_roots.bvh"
    got = read(src)
    assert isinstance(got, Read) and isinstance(got.value, Film)
    assert got.notes == read_bvh(src).notes and got.notes  # the capture has notes to say
    assert load_any(src).skeleton.names == got.value.skeleton.names


def test_films_and_figures_read_without_notes():
    got = read(DATA_DIR / "joint.file")
    assert got.notes == [] and len(got.value) == 1 and got.value.figure == "default"


def test_a_figure_file_can_be_written_and_says_it_drops_the_motion(tmp_path):
    film = load_any(BVH / "branching.bvh")
    out = tmp_path / "capture.file"
    dropped = save_any(film, out, comment="figure of branching.bvh")
    assert len(dropped) == 1 and "motion" in dropped[0] and str(len(film)) in dropped[0]
    assert out.read_text().splitlines()[1] == "# figure of branching.bvh"
    back = load_skeleton(out)
    assert back.names == film.skeleton.names
    np.testing.assert_array_equal(back.rest_positions, film.skeleton.rest_positions)


def test_menu_commands_read_with_the_errors_of_skipped_commands_as_notes(tmp_path, skeleton):
    f = tmp_path / "user-m-com.file"
    f.write_text(
        "AOHM-MENU-COMMANDS 1\ncommand GOOD\n  rotate RKNEE theta by 5\nend\n"
        "command BAD\n  rotate NOSUCH theta by 5\nend\n"
    )
    got = read(f, "menu-commands", joints=skeleton.names, points=skeleton.effector_names)
    assert [c.name for c in got.value] == ["GOOD"]
    assert len(got.notes) == 1 and isinstance(got.notes[0], FormatError) and got.notes[0].line == 6
    again = tmp_path / "again.file"
    assert write(got.value, again, "menu-commands") == []
    assert [c.name for c in read(again, "menu-commands").value] == ["GOOD"]


def test_path_files_read_and_write_through_the_registry(tmp_path, skeleton):
    f = tmp_path / "step.path"
    f.write_text(PATHS)
    (ankle,) = read(f, "paths", skeleton=skeleton).value["LANKLE"]
    assert (ankle.start, ankle.end, ankle.line) == (1, 11, 2)
    np.testing.assert_array_equal(ankle.points, [[9, 14, 25]])
    out = tmp_path / "again.path"
    assert write({"LANKLE": [ankle]}, out, "paths") == []
    (back,) = read(out, "paths").value["LANKLE"]
    np.testing.assert_array_equal(back.tangents, ankle.tangents)


def test_unknown_kinds_and_suffixes_are_refused():
    with pytest.raises(FormatError, match="unknown file kind '.txt'"):
        kind_of("x.txt")
    with pytest.raises(FormatError, match="expected one of .bvh, .file, .film"):
        read("x.png")  # pictures are not a film
    with pytest.raises(ValueError):
        read("x", "no-such-kind")


# --- as a person uses them: the CLI --------------------------------------------------------


def test_convert_a_capture_to_a_film_and_back(tmp_path, capsys):
    film_path, bvh_path = tmp_path / "capture.film", tmp_path / "again.bvh"
    assert main(["convert", str(BVH / "chain.bvh"), str(film_path)]) == 0
    assert main(["convert", str(film_path), str(bvh_path)]) == 0
    out = capsys.readouterr().out
    assert "figure embedded" in out and "Y up" in out
    first, again = load_any(BVH / "chain.bvh"), load_any(bvh_path)
    assert again.skeleton.names == first.skeleton.names and len(again) == len(first)


def test_interpolate_reads_a_path_file_through_the_registry(tmp_path, capsys):
    sk = default_skeleton()
    film = Film(sk, np.repeat(sk.rest_root()[None], 11, 0), np.repeat(sk.rest_state[None], 11, 0))
    film.keys[:] = False
    film.keys[[0, 10]] = True
    from aohm.io.film import save_film

    save_film(film, tmp_path / "two.film")
    (tmp_path / "step.path").write_text(PATHS)
    assert (
        main(
            [
                "interpolate",
                str(tmp_path / "two.film"),
                "--inbetweens",
                "9",
                "--path",
                str(tmp_path / "step.path"),
                "-o",
                str(tmp_path / "out.film"),
            ]
        )
        == 0
    )
    out = load_any(tmp_path / "out.film")
    from aohm.kinematics.fk import forward

    ankle = forward(out.skeleton, out.roots, out.angles).positions[:, sk.joint_index("LANKLE")]
    assert ankle[1:10, 1].max() > ankle[0, 1] + 5  # the ankle lifts along the path


@pytest.mark.parametrize(
    "name,text,args",
    [
        ("new.film", "AOHM-FILM 99\nfps 25\n", ["info", "{f}"]),
        ("new.file", "AOHM-FIGURE 99\n", ["info", "{f}"]),
        (
            "new.path",
            "AOHM-PATH 99\n",
            [
                "interpolate",
                str(DATA_DIR.parent / "films" / "wave.film"),
                "--inbetweens",
                "2",
                "--path",
                "{f}",
                "-o",
                "{out}",
            ],
        ),
    ],
)
def test_a_newer_version_is_refused_in_one_line_with_exit_2(tmp_path, capsys, name, text, args):
    f, out = tmp_path / name, tmp_path / "out.film"
    f.write_text(text)
    assert main([a.format(f=f, out=out) for a in args]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "Traceback" not in err
    assert err.startswith(f"aohm: {f}:1: ") and "99" in err and "this program reads version" in err
    assert not out.exists()


def test_a_newer_menu_command_file_is_one_error_and_loads_nothing(tmp_path, skeleton):
    from aohm.motion.library import load_library

    f = tmp_path / "user-m-com.file"
    f.write_text("AOHM-MENU-COMMANDS 99\ncommand X\n  rotate RKNEE theta by 1\nend\n")
    lib, errors = load_library(user_path=f)
    assert "X" not in lib and len(errors) == 1
    assert errors[0].line == 1 and "99" in errors[0].message and "reads version 1" in errors[0].message
