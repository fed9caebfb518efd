"""Flight: between a take-off and a landing the centre of mass falls under gravity with
constant horizontal speed — films/jump.film measured frame by frame, the parabola against its
formula, ``aohm check`` flagging a flight off gravity, and the bad inputs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.cli import main
from aohm.interp.balance import film_com
from aohm.interp.check import check_film
from aohm.interp.flight import G, FlightError, flights, fly, lowest, parabola
from aohm.io.film import load_film, save_film

JUMP = Path(__file__).resolve().parents[2] / "films" / "jump.film"


@pytest.fixture(scope="module")
def jump():
    return load_film(JUMP)


def _flight(film):
    [(a, b)] = flights(lowest(film))
    return a, b


def test_the_jump_has_one_flight_over_its_flight_key(jump):
    a, b = _flight(jump)
    keys = np.flatnonzero(jump.keys)
    assert b - a >= 8
    assert a in keys and b in keys  # take-off and landing are key-frames here
    assert any(a < k < b for k in keys)  # and a key in the air between them


def test_over_the_flight_the_centre_of_mass_falls_at_g_with_constant_horizontal_speed(jump):
    a, b = _flight(jump)
    c = film_com(jump)
    dt = 1.0 / jump.fps
    y = c[a : b + 1, 1]
    acc = (y[2:] - 2 * y[1:-1] + y[:-2]) / dt**2
    assert np.all(np.abs(acc + 981.0) <= 0.05 * 981.0), acc
    v = np.diff(c[a : b + 1][:, [0, 2]], axis=0) / dt
    speed = np.linalg.norm(v, axis=1)
    assert speed.max() - speed.min() <= 0.01 * speed.mean()
    assert speed.mean() > 50  # it does travel forward


def test_the_jump_checks_clean_and_stands_before_and_after(jump, capsys):
    assert check_film(jump).clean
    c = film_com(jump)
    assert c[0, 1] == pytest.approx(c[-1, 1], abs=1e-6)  # stands as tall at the end


def test_check_flags_a_flight_off_gravity(jump, tmp_path, capsys):
    a, b = _flight(jump)
    floaty = jump.copy()
    k = np.arange(a + 1, b)
    k = k[~jump.keys[k]]  # the inbetweens, kept as stored: a film made elsewhere
    floaty.roots[k, 1] += 30.0 * np.sin(np.pi * (k - a) / (b - a))  # a slower fall: the moon
    floaty.baked[k] = True
    floaty.flight[:] = False
    report = check_film(floaty)
    flags = [f for g in report.gaps for f in g.flags if f.kind == "flight"]
    assert len(flags) == 1 and flags[0].value > 10.0
    assert flags[0].frames == list(range(a + 2, b + 1))
    path = tmp_path / "moon.film"
    save_film(floaty, path)
    assert main(["check", str(path)]) == 1
    assert "off gravity" in capsys.readouterr().out
    # aohm fly puts it back on the parabola
    out = tmp_path / "back.film"
    assert main(["fly", str(path), "-o", str(out)]) == 0
    assert "flight from frame" in capsys.readouterr().out
    back = load_film(out)
    np.testing.assert_allclose(back.roots, jump.roots, atol=1e-6)
    assert check_film(back).counts()["flight"] == 0


@settings(max_examples=50, deadline=None)
@given(
    frames=st.integers(2, 40),
    fps=st.sampled_from([12.0, 24.0, 25.0, 30.0, 60.0, 120.0]),
    rise=st.floats(-50, 50),
    run=st.floats(-100, 100),
)
def test_the_parabola_meets_both_ends_and_falls_at_g(frames, fps, rise, run):
    start = np.array([0.0, 100.0, 0.0])
    end = np.array([run * 0.3, 100.0 + rise, run])
    p = parabola(start, end, frames, 1.0 / fps)
    np.testing.assert_allclose(p[0], start, atol=1e-9)
    np.testing.assert_allclose(p[-1], end, atol=1e-9)
    acc = (p[2:, 1] - 2 * p[1:-1, 1] + p[:-2, 1]) * fps**2
    np.testing.assert_allclose(acc, -G, rtol=1e-6)
    step = np.broadcast_to((end - start)[[0, 2]] / frames, (frames, 2))
    np.testing.assert_allclose(np.diff(p[:, [0, 2]], axis=0), step, atol=1e-9)


def test_a_flight_on_one_frame_or_without_a_frame_time_is_an_error(jump, tmp_path, capsys):
    with pytest.raises(FlightError, match="same frame"):
        fly(jump, 10, 10)
    with pytest.raises(FlightError, match="frame time"):
        fly(jump, frame_time=0.0)
    with pytest.raises(FlightError, match="same frame"):
        parabola([0, 0, 0], [1, 1, 1], 0, 0.04)
    assert main(["fly", str(JUMP), "-o", str(tmp_path / "x.film"), "--takeoff", "17", "--landing", "17"]) == 2
    err = capsys.readouterr().err
    assert "same frame" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x.film").exists()
    assert main(["fly", str(JUMP), "-o", str(tmp_path / "x.film"), "--takeoff", "17"]) == 2


def test_a_key_in_the_air_that_disagrees_is_moved_and_said(jump):
    a, b = _flight(jump)
    high = jump.copy()
    k = next(k for k in np.flatnonzero(jump.keys) if a < k < b)
    high.roots[k, 1] += 20.0
    out, report = fly(high)
    assert [f for f, _ in report.moved_keys] == [k + 1] and report.moved_keys[0][1] == pytest.approx(20.0, abs=1e-6)
    assert any("was moved" in line for line in report.lines())
    np.testing.assert_allclose(out.roots[k], jump.roots[k], atol=1e-6)
    np.testing.assert_allclose(out.angles, high.angles, atol=1e-9)  # rotations as the keys say


def test_a_capture_walking_a_few_cm_over_the_floor_has_no_flight():
    """The shared walk's lowest point runs 2 to 6.7 cm above y = 0: both feet are 'off the floor'
    for half a second at a time, but nothing rises like a jump."""
    low = 2.0 + 4.7 * np.abs(np.sin(np.linspace(0, 12 * np.pi, 1000)))
    low[::50] = 0.0
    assert flights(low) == []
    low[300:340] = 30.0  # and a hop among it is one
    assert len(flights(low)) == 1
