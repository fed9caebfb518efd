"""Numpy's warnings never reach the user: on every command-line path an
overflow or an invalid operation is one line and exit status 2, not a RuntimeWarning and a NaN
carried on into the output."""

from __future__ import annotations

import numpy as np
import pytest

from aohm import DATA_DIR
from aohm.cli import main

WAVE = DATA_DIR.parent / "films" / "wave.film"


def _overflowing(real):
    def load(*args, **kwargs):
        film = real(*args, **kwargs)
        film.roots[:] = np.array([1e308]) * 10  # what an unguarded sum of huge numbers does
        return film

    return load


def _dividing(real):
    def load(*args, **kwargs):
        film = real(*args, **kwargs)
        film.roots[:] = np.zeros(1) / np.zeros(1)  # 0/0: invalid, NaN
        return film

    return load


@pytest.mark.parametrize("bad", [_overflowing, _dividing])
@pytest.mark.parametrize("command", ["info", "convert", "interpolate", "render"])
def test_a_computation_gone_bad_is_one_line_and_nothing_written(tmp_path, monkeypatch, capsys, bad, command):
    import aohm.io.film as film_io

    monkeypatch.setattr(film_io, "parse_film", bad(film_io.parse_film))  # every .film goes through it
    out = tmp_path / ("out.png" if command == "render" else "out.film")
    args = {
        "info": ["info", str(WAVE)],
        "convert": ["convert", str(WAVE), str(out)],
        "interpolate": ["interpolate", str(WAVE), "-o", str(out)],
        "render": ["render", str(WAVE), "-o", str(out), "--quiet"],
    }[command]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no finite number" in err and "Warning" not in err
    assert not out.exists()


def test_intended_infinities_inside_errstate_still_work():
    from aohm.cli.numbers import no_silent_numbers

    with no_silent_numbers():
        with np.errstate(divide="ignore"):
            assert np.isinf(np.ones(1) / np.zeros(1)).all()
