"""Film format versions: version 2 adds the 'shifts' line of sliding joints; a
version-1 film still loads; a bad 'shifts' line is a FormatError naming its line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from aohm.errors import FormatError
from aohm.io.bvh import load_bvh
from aohm.io.film import FILM_VERSION, film_text, parse_film, save_film
from aohm.io.figure import default_skeleton
from aohm.model.film import Film

CAPTURE = Path(__file__).parent / "data" / "bvh" / "hips_below_still_root.bvh"


def test_a_version_1_film_loads_as_a_film_without_shifts():
    film = Film.single(default_skeleton())
    text = film_text(film).replace(f"AOHM-FILM {FILM_VERSION}", "AOHM-FILM 1", 1)
    back = parse_film(text)
    assert back.shifts is None
    np.testing.assert_array_equal(back.angles, film.angles)


def test_films_are_written_in_the_current_version_and_name_sliding_joints_only_when_there_are():
    assert film_text(Film.single(default_skeleton())).splitlines()[0] == f"AOHM-FILM {FILM_VERSION}"
    assert "\nshifts " not in film_text(Film.single(default_skeleton()))
    text = film_text(load_bvh(CAPTURE), embed="")
    assert "\nshifts 2 Hips Spine\n" in text  # both have position channels in the file


def _capture_text(tmp_path):
    save_film(load_bvh(CAPTURE), tmp_path / "c.film")
    return (tmp_path / "c.film").read_text()


@pytest.mark.parametrize(
    "line, says",
    [
        ("shifts 2 Hips Nobody", "not a joint"),
        ("shifts 2 Hips LeftUpLeg", "does not slide"),
        ("shifts 3 Hips Spine", "count"),
        ("shifts 2 Hips Hips", "twice"),
    ],
)
def test_a_bad_shifts_line_is_refused_on_its_line(tmp_path, line, says):
    text = _capture_text(tmp_path).replace("shifts 2 Hips Spine", line)
    with pytest.raises(FormatError) as e:
        parse_film(text, tmp_path / "c.film")
    want = text.splitlines().index(line) + 1
    assert e.value.line == want and says in str(e.value)


def test_a_shifts_line_in_a_version_1_film_is_not_read(tmp_path):
    text = _capture_text(tmp_path).replace(f"AOHM-FILM {FILM_VERSION}", "AOHM-FILM 1", 1)
    with pytest.raises(FormatError):
        parse_film(text, tmp_path / "c.film")


def test_a_newer_version_is_refused_naming_both():
    text = film_text(Film.single(default_skeleton())).replace(
        f"AOHM-FILM {FILM_VERSION}", f"AOHM-FILM {FILM_VERSION + 1}", 1
    )
    with pytest.raises(FormatError, match=f"versions 1 to {FILM_VERSION}"):
        parse_film(text)
