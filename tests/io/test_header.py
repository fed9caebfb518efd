"""The one header reader (aohm/io/header.py): versions 1..current read, newer ones refused in one
line naming both, upgrade steps run from the version read to the current one."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from aohm.errors import FormatError
from aohm.io.film import FILM_HEADER, parse_film
from aohm.io.header import Header
from aohm.io.text import content_lines


def _append(tag):
    def step(fields, path):
        return [*fields, tag]

    return step


THREE = Header("AOHM-TEST", 3, "test format", upgrades=(_append("1→2"), _append("2→3")))


def read(text, path, first_line=1):
    return THREE.check_lines(content_lines(text, first_line), path, first_line)


@pytest.mark.parametrize("version", [1, 2, 3])
def test_every_version_up_to_the_current_one_is_read(version):
    assert read(f"# a comment\n\nAOHM-TEST {version}\nbody\n", "t.test") == version


@pytest.mark.parametrize("version,steps", [(1, ["1→2", "2→3"]), (2, ["2→3"]), (3, [])])
def test_upgrade_runs_one_step_per_version_from_the_one_read(version, steps):
    assert THREE.upgrade([], version, "t.test") == steps


@given(st.integers(min_value=4, max_value=10**30))
def test_a_newer_version_is_refused_naming_both(newer):
    with pytest.raises(FormatError) as e:
        read(f"AOHM-TEST {newer}\n", "t.test")
    assert e.value.line == 1 and e.value.path == "t.test"
    assert str(newer) in e.value.message and "versions 1 to 3" in e.value.message
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("word", ["0", "-1", "01", "1.0", "two", "²"])
def test_versions_that_were_never_written_are_refused(word):
    with pytest.raises(FormatError) as e:
        read(f"\nAOHM-TEST {word}\n", "t.test")
    assert e.value.line == 2 and "unsupported test format version" in e.value.message


def test_a_missing_version_or_extra_words_are_refused():
    for text in ("AOHM-TEST\n", "AOHM-TEST 1 2\n"):
        with pytest.raises(FormatError, match="unsupported test format version"):
            read(text, "t.test")


def test_wrong_magic_and_empty_files_name_the_expected_header():
    with pytest.raises(FormatError) as e:
        read("\n\nAOHM-FILM 1\n", "t.test")
    assert e.value.line == 3 and "'AOHM-TEST 3'" in e.value.message and "'AOHM-FILM'" in e.value.message
    with pytest.raises(FormatError) as e:
        read("# only a comment\n", "t.test", first_line=7)
    assert e.value.line == 7 and "empty file" in e.value.message


def test_a_format_needs_one_step_per_older_version():
    with pytest.raises(ValueError):
        Header("AOHM-TEST", 2, "test format")
    with pytest.raises(ValueError):
        Header("AOHM-TEST", 1, "test format", upgrades=(_append("x"),))


def test_writers_write_the_current_version():
    assert THREE.line == "AOHM-TEST 3"
    assert FILM_HEADER.line.startswith("AOHM-FILM ")


def test_a_film_of_a_newer_version_is_refused_in_one_line():
    newer = FILM_HEADER.current + 1
    with pytest.raises(FormatError) as e:
        parse_film(f"# made by a later program\nAOHM-FILM {newer}\nfps 25\n", "new.film")
    assert e.value.line == 2
    assert f"'{newer}'" in e.value.message and FILM_HEADER.reads in e.value.message
