"""``aohm check``: exit 0 clean, 1 flagged, 2 bad input; and interpolate's new bad inputs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aohm.cli import main
from aohm.io.film import save_film
from aohm.model.film import Film


def _film(skeleton, tmp_path, sink=0.0):
    n = 7
    roots = np.broadcast_to(skeleton.rest_root(), (n, 3)).copy()
    roots[3, 1] -= sink
    angles = np.broadcast_to(skeleton.rest_state, (n, len(skeleton), 3)).copy()
    keys = np.zeros(n, bool)
    keys[[0, -1]] = True
    path = tmp_path / f"f{sink:g}.film"
    save_film(Film(skeleton, roots, angles, keys), path)
    return path


def test_a_clean_film_exits_0_and_says_so(skeleton, tmp_path, capsys):
    assert main(["check", str(_film(skeleton, tmp_path))]) == 0
    assert "clean: 1 gap checked, nothing flagged" in capsys.readouterr().out


def test_a_flagged_film_exits_1_with_the_frames_in_words_and_in_json(skeleton, tmp_path, capsys):
    path = _film(skeleton, tmp_path, sink=4.0)
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out
    assert "keys 1–7: a foot goes 4 cm under the floor at frame 4" in out
    assert main(["check", str(path), "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["clean"] is False and d["gaps"][0]["keys"] == [1, 7]
    kinds = {f["kind"]: f for f in d["gaps"][0]["flags"]}
    assert kinds["floor"]["frames"] == [4] and kinds["floor"]["value"] == pytest.approx(4.0)
    main(["check", str(path), "--floor", "-10", "--json"])  # judged against another floor
    assert "floor" not in {f["kind"] for g in json.loads(capsys.readouterr().out)["gaps"] for f in g["flags"]}


def test_the_readme_first_film_is_clean(tmp_path, capsys, data_dir):
    film = tmp_path / "steps.film"
    joint = str(data_dir / "joint.file")
    assert main(["apply", joint, "--command", "STEP-RIGHT", "--append", "-o", str(film)]) == 0
    assert main(["apply", str(film), "--command", "STEP-LEFT", "--append", "-o", str(film)]) == 0
    assert main(["interpolate", str(film), "--inbetweens", "12", "-o", str(film)]) == 0
    out = capsys.readouterr().out
    assert "gap 1: left foot held" in out and "gap 2: a foot kept on the floor" in out
    assert "NECK" not in out
    assert main(["check", str(film)]) == 0


@pytest.mark.parametrize(
    "args, words",
    [
        (["--tolerance", "-1"], "0 or more"),
        (["--tolerance", "nan"], "finite"),
        (["--tolerance", "inf"], "finite"),
        (["--floor", "nan"], "finite"),
        (["--floor", "lots"], "height"),
    ],
)
def test_bad_numbers_are_one_line_and_exit_2(skeleton, tmp_path, capsys, args, words):
    path = _film(skeleton, tmp_path)
    with pytest.raises(SystemExit) as e:
        main(["check", str(path), *args])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err


def test_a_file_that_is_not_a_film_exits_2(tmp_path, capsys):
    bad = tmp_path / "notes.film"
    bad.write_text("this is not a film\n")
    assert main(["check", str(bad)]) == 2
    assert "notes.film" in capsys.readouterr().err
    assert main(["check", str(tmp_path / "missing.film")]) == 2


@pytest.mark.parametrize("args", [["--contact-tolerance", "-0.5"], ["--contact-tolerance", "nan"], ["--floor", "inf"]])
def test_interpolate_refuses_bad_contact_tolerances_and_floors(skeleton, tmp_path, capsys, args):
    path = _film(skeleton, tmp_path)
    out = tmp_path / "out.film"
    with pytest.raises(SystemExit) as e:
        main(["interpolate", str(path), "-n", "3", "-o", str(out), *args])
    assert e.value.code == 2 and not out.exists()
