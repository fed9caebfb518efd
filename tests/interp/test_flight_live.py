"""Flight as part of inbetweening: gaps marked in the air (``Film.flight``) are evaluated so that
the centre of mass falls under gravity, measured against the closed form; edits of the keys keep
it so; the film file keeps the mark; ``aohm fly --keep-keys`` keeps the key in the air and
adjusts the flight's time to it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.cli import main
from aohm.errors import FormatError
from aohm.interp.balance import film_com
from aohm.interp.check import check_film
from aohm.interp.flight import FlightError, flight_frames, fly
from aohm.interp.live import disagreement, evaluate, interpolate, settle
from aohm.io.film import load_film, save_film
from aohm.model.film import Film
from aohm.model.pose import Pose

JUMP = Path(__file__).resolve().parents[2] / "films" / "jump.film"
G = 981.0  # cm/s², written out here: the test does not take the module's


@pytest.fixture
def jump():
    return load_film(JUMP)


def _keys(film):
    return np.flatnonzero(film.keys)


def _flight(film):
    kf = _keys(film)
    on = np.flatnonzero(film.flight[kf[:-1]])
    return int(kf[on[0]]), int(kf[on[-1] + 1])


def _closed_form(c, a, b, dt):
    """The centre of mass from frame a to b as gravity moves it, from its ends alone:
    y(t) = y_a + v0 t − g t² / 2 with v0 fixed by y_b, x and z linear in t."""
    t = np.arange(b - a + 1) * dt
    tau = t[-1]
    v0 = (c[b, 1] - c[a, 1]) / tau + G * tau / 2
    out = c[a] + np.outer(t / tau, c[b] - c[a])
    out[:, 1] = c[a, 1] + v0 * t - G * t * t / 2
    return out


def test_the_jump_marks_its_flight_and_its_evaluation_is_the_closed_form(jump):
    a, b = _flight(jump)
    assert (a, b) == (16, 28)  # frames 17 to 29, the take-off and landing keys
    assert disagreement(jump) is None  # the stored inbetweens are the evaluation
    c = film_com(jump)
    np.testing.assert_allclose(c[a : b + 1], _closed_form(c, a, b, 1 / jump.fps), atol=1e-6)


def test_an_edit_of_the_take_off_key_reaches_the_whole_flight(jump):
    a, b = _flight(jump)
    k = next(int(f) for f in _keys(jump) if a < f < b)
    before = jump.roots.copy()
    pose = jump.load_frame(a + 1)
    pose.angles[jump.skeleton.joint_index("LSHOULDER"), 0] += 30.0  # the arms swing up at take-off
    pose.angles[jump.skeleton.joint_index("RSHOULDER"), 0] += 30.0
    pose.root = pose.root + np.array([0.0, 0.0, -10.0])  # from 10 cm further back
    jump.save_frame(pose, a + 1)
    settle(jump)
    assert disagreement(jump) is None  # the live film agrees with its keys
    assert np.abs(jump.roots[k + 1 : b] - before[k + 1 : b]).max() > 0.1  # the far gap moved too
    np.testing.assert_array_equal(jump.roots[k], before[k])  # the key in the air did not
    flown, _ = fly(jump)  # and aohm fly puts it back on the new parabola
    c = film_com(flown)
    np.testing.assert_allclose(c[a : b + 1], _closed_form(c, a, b, 1 / jump.fps), atol=1e-6)


def test_a_key_in_the_air_off_the_parabola_is_kept_and_the_body_passes_through_it(jump):
    a, b = _flight(jump)
    k = next(int(f) for f in _keys(jump) if a < f < b)
    pose = jump.load_frame(k + 1)
    pose.root = pose.root + np.array([0.0, 6.0, 0.0])
    jump.save_frame(pose, k + 1)
    settle(jump)
    assert disagreement(jump) is None
    np.testing.assert_allclose(jump.roots[k], pose.root)  # the animator's key stays
    c = film_com(jump)
    y = c[a : b + 1, 1]
    jumps = np.abs(np.diff(y, 2)) * jump.fps**2
    assert jumps.max() < 2 * G  # no pop at the key: smooth through it


def test_interpolating_again_keeps_the_flight(jump):
    counts = np.diff(_keys(jump)) - 1
    out, _ = interpolate(jump, counts + 2)
    a, b = _flight(out)
    assert b - a == 28 - 16 + 4  # the two gaps in the air are still marked
    assert disagreement(out) is None
    # a longer flight puts its parabola higher than the key in the air, which stays as keyed
    k = next(int(f) for f in _keys(out) if a < f < b)
    np.testing.assert_allclose(out.roots[k], jump.roots[next(int(f) for f in _keys(jump) if 16 < f < 28)])
    flown, report = fly(out)
    assert report.moved_keys and report.moved_keys[0][0] == k + 1
    c = film_com(flown)
    np.testing.assert_allclose(c[a : b + 1], _closed_form(c, a, b, 1 / out.fps), atol=1e-6)


def test_the_film_file_keeps_the_flight_and_says_bad_values_with_the_line(jump, tmp_path):
    path = tmp_path / "j.film"
    save_film(jump, path)
    again = load_film(path)
    np.testing.assert_array_equal(again.flight, jump.flight)
    text = path.read_text()
    assert text.count("flight on") == 2
    lines = text.splitlines()
    bad = [ln.replace("flight on", "flight maybe", 1) if "flight on" in ln else ln for ln in lines]
    (tmp_path / "bad.film").write_text("\n".join(bad) + "\n")
    with pytest.raises(FormatError) as e:
        load_film(tmp_path / "bad.film")
    assert e.value.line == next(i + 1 for i, ln in enumerate(bad) if "flight maybe" in ln)
    last = len(jump)
    bad = [ln if ln != "end gaps" else f"{last} flight on\nend gaps" for ln in lines]
    (tmp_path / "last.film").write_text("\n".join(bad) + "\n")
    with pytest.raises(FormatError, match="last key"):
        load_film(tmp_path / "last.film")


def _hop(rise, forward, fps, n1, n2):
    """Stand, a key in the air ``rise`` cm up and half-way forward, land ``forward`` cm on."""
    from aohm.io.figure import default_skeleton

    sk = default_skeleton()
    stand = Pose.initial(sk)
    air, land = stand.copy(), stand.copy()
    air.root = stand.root + np.array([0.0, rise, forward / 2])
    land.root = stand.root + np.array([0.0, 0.0, forward])
    keys = np.zeros(n1 + n2 + 3, bool)
    keys[[0, n1 + 1, n1 + n2 + 2]] = True
    roots = np.repeat(stand.root[None], len(keys), 0)
    roots[n1 + 1], roots[-1] = air.root, land.root
    film = Film(sk, roots, np.repeat(stand.angles[None], len(keys), 0), keys, fps=fps, baked=np.zeros(len(keys), bool))
    return film


@settings(max_examples=15, deadline=None)
@given(
    rise=st.floats(15, 60),
    forward=st.floats(0, 120),
    fps=st.sampled_from([24.0, 25.0, 30.0, 60.0]),
    n1=st.integers(3, 12),
    n2=st.integers(3, 12),
)
def test_keep_keys_adjusts_the_flight_time_to_the_key_in_the_air(rise, forward, fps, n1, n2):
    film = _hop(rise, forward, fps, n1, n2)
    out, report = fly(film, 1, n1 + n2 + 3, keep_keys=True)
    kf = _keys(out)
    assert len(kf) == 3
    np.testing.assert_allclose(out.roots[kf[1]], film.roots[n1 + 1])  # the key in the air is kept
    # the closed form: a key h above the take-off line at the fraction α of the flight
    alpha = (n1 + 1) / (n1 + n2 + 2)
    tau = np.sqrt(2 * rise / (G * alpha * (1 - alpha)))
    frames = kf[2] - kf[0]
    assert abs(frames - tau * fps) <= 0.5 + 1e-9
    assert abs((kf[1] - kf[0]) - alpha * frames) <= 0.5 + 1e-9
    assert report.retimed and report.retimed[0][3] == pytest.approx(frames / fps)
    assert disagreement(out) is None
    c = film_com(out)
    acc = np.diff(c[kf[0] : kf[2] + 1, 1], 2) * fps**2
    assert abs(acc.mean() + G) <= 0.1 * G  # the check's rule: within 10 % of gravity


def test_keep_keys_refuses_a_key_below_the_line(tmp_path, capsys):
    film = _hop(-5.0, 40.0, 25.0, 5, 5)
    with pytest.raises(FlightError, match="not above"):
        fly(film, 1, 13, keep_keys=True)
    with pytest.raises(FlightError, match="no key in the air"):
        flight_frames(np.zeros((2, 3)), np.array([0, 5]), 0.04)
    path = tmp_path / "low.film"
    save_film(evaluate(film), path)
    assert (
        main(["fly", str(path), "-o", str(tmp_path / "o.film"), "--takeoff", "1", "--landing", "13", "--keep-keys"])
        == 2
    )
    err = capsys.readouterr().err
    assert "not above" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o.film").exists()


def test_aohm_fly_keep_keys_on_a_raised_key(jump, tmp_path, capsys):
    a, b = _flight(jump)
    k = next(int(f) for f in _keys(jump) if a < f < b)
    pose = jump.load_frame(k + 1)
    pose.root = pose.root + np.array([0.0, 20.0, 0.0])
    jump.save_frame(pose, k + 1)
    settle(jump)
    path = tmp_path / "high.film"
    save_film(jump, path)
    assert main(["fly", str(path), "-o", str(tmp_path / "kept.film"), "--keep-keys"]) == 0
    assert "is now" in capsys.readouterr().out
    kept = load_film(tmp_path / "kept.film")
    a2, b2 = _flight(kept)
    assert b2 - a2 > b - a  # higher: longer in the air
    k2 = next(int(f) for f in _keys(kept) if a2 < f < b2)
    np.testing.assert_allclose(kept.roots[k2], pose.root)
    assert check_film(kept).clean


def test_aohm_interpolate_keeps_the_gaps_in_the_air(tmp_path, capsys):
    out = tmp_path / "again.film"
    assert main(["interpolate", str(JUMP), "-o", str(out)]) == 0  # the same spacing: the same film
    again, jump = load_film(out), load_film(JUMP)
    np.testing.assert_array_equal(again.flight, jump.flight)
    np.testing.assert_allclose(again.roots, jump.roots, atol=1e-9)
    assert main(["interpolate", str(JUMP), "--inbetweens", "8", "-o", str(out)]) == 0
    longer = load_film(out)
    assert longer.flight.sum() == 2 and disagreement(longer) is None
    # the key in the air stays as keyed, off the longer flight's parabola: check says so, fly mends it
    assert main(["check", str(out)]) == 1
    assert "off gravity" in capsys.readouterr().out
    assert main(["fly", str(out), "-o", str(out)]) == 0
    assert main(["check", str(out)]) == 0


def test_check_judges_a_marked_flight_however_low_it_rises():
    """A hop whose key in the air is 6 cm up is no flight by the frames (the lowest point must rise
    10 cm), but marked in the air it is one: 14 frames at 25 fps put gravity's apex 38 cm up, so
    the key is flagged off gravity, and flown onto the parabola it is clean."""
    film = evaluate(_hop(6.0, 20.0, 25.0, 6, 6))
    assert check_film(film).counts()["flight"] == 0  # unmarked: no flight to judge
    marked = film.copy()
    marked.flight[_keys(marked)[:2]] = True
    evaluate(marked)
    assert check_film(marked).counts()["flight"] == 1
    flown, report = fly(marked, 1, len(marked))
    assert report.moved_keys and report.moved_keys[0][1] > 20.0
    assert check_film(flown).counts()["flight"] == 0
