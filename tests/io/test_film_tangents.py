"""Tangent types in the film file: every key's type (a whole key's or a joint's own) round-trips
to the bit, a film written before them reads with the default ("auto") and the same text, and a
bad tangent word is refused on its line."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.errors import FormatError
from aohm.io.film import film_text, parse_film
from aohm.model.film import Film
from aohm.model.gaps import DEFAULT_TANGENT, TANGENTS

from tests.io.test_film_live_format import _film


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_tangent_types_round_trip_to_the_bit(skeleton, seed):
    film = _film(skeleton, seed)
    rng = np.random.default_rng(seed + 1)
    keyed = np.flatnonzero(film.keys | film.joint_keys.any(axis=1))
    film.tangent[keyed] = rng.integers(0, len(TANGENTS), len(keyed))
    film.tcb[keyed] = np.where(rng.random((len(keyed), 1)) < 0.5, rng.uniform(-1, 1, (len(keyed), 3)), 0.0)
    text = film_text(film)
    back = parse_film(text)
    assert back.tangent[keyed].tobytes() == film.tangent[keyed].tobytes()
    assert back.tcb[keyed].tobytes() == film.tcb[keyed].tobytes()
    for name in ("roots", "angles", "keys", "joint_keys", "baked"):
        assert getattr(back, name).tobytes() == getattr(film, name).tobytes(), name
    assert film_text(back) == text


def test_a_film_without_tangent_words_reads_auto_and_writes_the_same_text(skeleton):
    film = Film(skeleton, np.zeros((3, 3)), np.zeros((3, len(skeleton), 3)), [True, False, True])
    film.tcb[0] = [0.5, 0, 0]
    text = film_text(film)
    assert "tangent" not in text.split("frames")[0]  # the gaps line as it always was
    back = parse_film(text)
    assert (back.tangent == TANGENTS.index(DEFAULT_TANGENT)).all()
    assert film_text(back) == text


@pytest.mark.parametrize("word, part", [("bendy", "unknown tangent 'bendy'"), ("", "tangent needs 1 value")])
def test_a_bad_tangent_is_refused_on_its_line(skeleton, word, part):
    film = Film(skeleton, np.zeros((3, 3)), np.zeros((3, len(skeleton), 3)), [True, False, True])
    film.tangent[0] = TANGENTS.index("flat")
    text = film_text(film).replace("tangent flat", f"tangent {word}".rstrip())
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("1 mode")) + 1
    with pytest.raises(FormatError) as e:
        parse_film(text, "x.film")
    assert part in e.value.message and e.value.line == at
