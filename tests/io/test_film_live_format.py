"""Film format 3: keys per joint, gap settings and the inbetweener's settings round-trip to the
bit; older versions read their inbetweens as baked; bad blocks are refused on their line."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from aohm.errors import FormatError
from aohm.io.film import FILM_VERSION, film_text, parse_film
from aohm.model.film import Film
from aohm.model.gaps import INBETWEENER, MODES, Inbetweening


def _film(skeleton, seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 20))
    keys = rng.random(n) < 0.4
    keys[0] = keys[-1] = True
    film = Film(
        skeleton,
        rng.uniform(-100, 100, (n, 3)),
        rng.uniform(-180, 180, (n, len(skeleton), 3)),
        keys,
        baked=rng.random(n) < 0.5,
        inbetweening=Inbetweening(
            stage2=bool(rng.integers(2)),
            contact=float(rng.uniform(0, 3)),
            floor=None if rng.integers(2) else float(rng.uniform(-5, 5)),
            clamp=bool(rng.integers(2)),
        ),
    )
    at = np.flatnonzero(keys)
    film.tcb[at] = np.where(rng.random((len(at), 1)) < 0.5, rng.uniform(-1, 1, (len(at), 3)), 0.0)
    film.ease[at] = np.where(rng.random((len(at), 1)) < 0.5, rng.uniform(0, 0.5, (len(at), 2)), 0.0)
    film.mode[at] = rng.integers(0, len(MODES), len(at))
    inb = np.flatnonzero(~keys)
    if len(inb):
        f = int(rng.choice(inb))
        film.joint_keys[f, rng.choice(len(skeleton), 3, replace=False)] = True
        film.baked[f] = False
    return film


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000))
def test_a_live_film_round_trips_to_the_bit(skeleton, seed):
    film = _film(skeleton, seed)
    back = parse_film(film_text(film))
    at = np.flatnonzero(film.keys)
    for name in ("roots", "angles", "keys", "joint_keys", "baked"):
        assert getattr(back, name).tobytes() == getattr(film, name).tobytes(), name
    # settings live at the keys (a gap's at the key that starts it)
    assert back.tcb[at].tobytes() == film.tcb[at].tobytes() and back.ease[at].tobytes() == film.ease[at].tobytes()
    assert np.array_equal(back.mode[at], film.mode[at]) and back.inbetweening == film.inbetweening
    assert film_text(back) == film_text(film)


def test_version_2_inbetweens_read_as_baked_and_version_1_too(skeleton):
    film = Film(skeleton, np.zeros((3, 3)), np.zeros((3, len(skeleton), 3)), [True, False, True])
    film.baked[:] = False
    text = film_text(film)
    assert " I " not in text and "\nI " in text
    for version in (1, 2):
        old = text.replace(f"AOHM-FILM {FILM_VERSION}", f"AOHM-FILM {version}", 1)
        old = old.replace(f"inbetweener {INBETWEENER}\n", "")  # not a line they knew
        assert parse_film(old).baked.tolist() == [False, True, False]
    assert parse_film(text).baked.tolist() == [False, False, False]


def test_inbetweens_another_inbetweener_made_open_as_saved(skeleton):
    """A program whose inbetweener changed opens a film the old one evaluated as it was saved
    (its I frames baked), instead of calling them a contradiction; a newer one is refused."""
    film = Film(skeleton, np.zeros((3, 3)), np.zeros((3, len(skeleton), 3)), [True, False, True])
    film.baked[:] = False
    text = film_text(film)
    assert f"\ninbetweener {INBETWEENER}\n" in text
    older = text.replace(f"inbetweener {INBETWEENER}", f"inbetweener {INBETWEENER - 1}")
    if INBETWEENER > 1:
        assert parse_film(older).baked.tolist() == [False, True, False]
    unnamed = text.replace(f"inbetweener {INBETWEENER}\n", "")
    assert parse_film(unnamed).baked.tolist() == [False, True, False]
    with pytest.raises(FormatError, match="newer than this program"):
        parse_film(text.replace(f"inbetweener {INBETWEENER}", f"inbetweener {INBETWEENER + 1}"), "f.film")


def _text_with(skeleton, block: str) -> str:
    film = Film(skeleton, np.zeros((3, 3)), np.zeros((3, len(skeleton), 3)), [True, False, True])
    return film_text(film).replace("\nframes 3", "\n" + block + "\nframes 3")


@pytest.mark.parametrize(
    "block, says",
    [
        ("begin joint-keys\nTAIL 2\nend joint-keys", "'TAIL' is not a joint"),
        ("begin joint-keys\nRELBOW 9\nend joint-keys", "not a frame of the film"),
        ("begin joint-keys\nRELBOW 1\nend joint-keys", "whole key already"),
        ("begin gaps\n1 wobble 3\nend gaps", "unknown setting 'wobble'"),
        ("begin gaps\n1 mode cubic\nend gaps", "unknown mode 'cubic'"),
        ("begin gaps\n2 mode linear\nend gaps", "not a key-frame"),
        ("begin gaps\n1 tension 4\nend gaps", "in [-1, 1]"),
        ("inbetweening stage2 maybe", "on or off"),
        ("inbetweening stiffness 3", "unknown setting 'stiffness'"),
    ],
)
def test_bad_live_lines_are_refused_on_their_line(skeleton, block, says):
    text = _text_with(skeleton, block)
    with pytest.raises(FormatError) as e:
        parse_film(text, "f.film")
    bad_line = next(
        i
        for i, ln in enumerate(text.splitlines(), 1)
        if ln in block.splitlines()[1:2] or ln == block.splitlines()[0] and "inbetweening" in ln
    )
    assert says in str(e.value) and e.value.line == bad_line


def test_a_newer_version_is_refused():
    from aohm.io.figure import default_skeleton

    text = film_text(Film.single(default_skeleton())).replace(
        f"AOHM-FILM {FILM_VERSION}", f"AOHM-FILM {FILM_VERSION + 1}", 1
    )
    with pytest.raises(FormatError, match=f"versions 1 to {FILM_VERSION}"):
        parse_film(text, "new.film")
