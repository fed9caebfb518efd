"""One limit on coordinates and angles for every reader and writer:
the sweep's reproducers, and the property that anything a writer writes reads back."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aohm import DATA_DIR
from aohm.cli import main
from aohm.errors import FormatError
from aohm import policy
from aohm.io.atomic import SaveError
from aohm.io.bvh import read_bvh
from aohm.io.bvh_export import save_bvh
from aohm.io.bvh_parse import parse_bvh
from aohm.io.figure import default_skeleton
from aohm.io.film import load_film, parse_film, save_film
from aohm.model.film import Film

ROOT = DATA_DIR.parent
BVH = ROOT / "tests" / "io" / "data" / "bvh"
C, A = policy.MAX_COORDINATE, policy.MAX_ANGLE


def _wave_with_root(x: str) -> str:
    lines = (ROOT / "films" / "wave.film").read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith(("K ", "I ")))
    w = lines[k].split()
    w[1] = x
    lines[k] = " ".join(w)
    return "\n".join(lines) + "\n", k + 1


# --- defect 1: an End Site OFFSET without the limit --------------------------------------------
@pytest.mark.parametrize("offset", ["1e200 1e200 1e200", "1e13 0 0", "-1e13 0 0"])
def test_an_end_site_beyond_the_limit_is_refused_on_its_line(tmp_path, offset, capsys):
    text = (BVH / "branching.bvh").read_text()
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if ln.strip() == "OFFSET 0 -88 0")
    src = tmp_path / "tip.bvh"
    src.write_text(text.replace("OFFSET 0 -88 0", f"OFFSET {offset}", 1))
    with pytest.raises(FormatError) as e:
        read_bvh(src)
    assert e.value.line == line and f"beyond ±{C:g}" in e.value.message
    out = tmp_path / "tip.film"
    assert main(["convert", str(src), str(out)]) == 2
    err = capsys.readouterr().err
    assert not out.exists() and err.count("\n") == 1 and "End Site" in err


def test_an_end_site_at_the_limit_converts_and_reopens(tmp_path):
    text = (BVH / "branching.bvh").read_text()
    src = tmp_path / "tip.bvh"
    src.write_text(text.replace("OFFSET 0 -88 0", "OFFSET 0 -999999999000 0", 1))
    out = tmp_path / "tip.film"
    assert main(["convert", str(src), str(out)]) == 0
    assert np.isfinite(load_film(out).angles).all()


# --- defect 2: the film reader took roots and angles up to ±1.8e308 ----------------------------
@pytest.mark.parametrize("x", ["1e308", "-1.79e308", "1e13", "1000000000000.0002"])
def test_a_film_root_beyond_the_limit_is_refused_on_its_line(x):
    text, line = _wave_with_root(x)
    with pytest.raises(FormatError) as e:
        parse_film(text, "far.film")
    assert e.value.line == line and f"beyond ±{C:g}" in e.value.message


def test_a_film_angle_beyond_the_limit_is_refused_on_its_line():
    lines = (ROOT / "films" / "wave.film").read_text().splitlines()
    ks = [i for i, ln in enumerate(lines) if ln.startswith(("K ", "I "))]
    w = lines[ks[2]].split()
    w[6] = "36000.5"
    lines[ks[2]] = " ".join(w)
    with pytest.raises(FormatError) as e:
        parse_film("\n".join(lines), "turns.film")
    assert e.value.line == ks[2] + 1 and f"beyond ±{A:g}°" in e.value.message
    lines.insert(ks[0], "# a comment: the careful reader, not the bulk one")
    with pytest.raises(FormatError) as e:
        parse_film("\n".join(lines), "turns.film")
    assert e.value.line == ks[2] + 2


@pytest.mark.parametrize("command", ["interpolate", "convert"])
def test_commands_refuse_a_film_root_of_1e308_instead_of_writing_nan(tmp_path, command, capsys):
    text, _ = _wave_with_root("1e308")
    src = tmp_path / "far.film"
    src.write_text(text)
    out = tmp_path / ("out.film" if command == "interpolate" else "out.bvh")
    args = [command, str(src), "-o", str(out)] if command == "interpolate" else [command, str(src), str(out)]
    assert main(args) == 2
    assert not out.exists() and capsys.readouterr().err.count("\n") == 1


def test_writers_refuse_what_their_readers_would_refuse(tmp_path):
    sk = default_skeleton()
    roots = np.zeros((2, 3))
    roots[1, 0] = 1e13
    film = Film(sk, roots, np.zeros((2, len(sk), 3)), np.ones(2, bool))
    for name, save in (("a.film", save_film), ("a.bvh", save_bvh)):
        with pytest.raises(SaveError, match=r"frame 2: root 1e\+13 is beyond"):
            save(film, tmp_path / name)
    assert list(tmp_path.iterdir()) == []


# --- the property: anything written reads back, extreme legal values included -------------------
EXTREME = st.sampled_from([C, -C, np.nextafter(C, 0), 0.0, -0.0, 1e-300, 5e-324])
COORD = st.one_of(EXTREME, st.floats(-C, C, allow_nan=False))
ANGLE = st.one_of(st.sampled_from([A, -A, 0.0, 180.0, -180.0]), st.floats(-A, A, allow_nan=False))


@st.composite
def films(draw):
    sk = draw(st.sampled_from(["default", "slides"]))
    sk = default_skeleton() if sk == "default" else _sliding_skeleton()
    n = draw(st.integers(1, 3))
    roots = np.array(draw(st.lists(COORD, min_size=3 * n, max_size=3 * n))).reshape(n, 3)
    angles = np.array(draw(st.lists(ANGLE, min_size=3 * n * len(sk), max_size=3 * n * len(sk))))
    shifts = None
    if sk.translating.any():
        shifts = np.array(draw(st.lists(COORD, min_size=3 * n * len(sk), max_size=3 * n * len(sk))))
    keys = np.array(draw(st.lists(st.booleans(), min_size=n, max_size=n)))
    fps = draw(
        st.one_of(
            st.sampled_from([policy.MIN_FPS, policy.MAX_FPS, 25.0, 1 / 3]), st.floats(policy.MIN_FPS, policy.MAX_FPS)
        )
    )
    return Film(
        sk,
        roots,
        angles.reshape(n, len(sk), 3),
        keys,
        figure="embedded" if sk.translating.any() else "default",
        shifts=None if shifts is None else shifts.reshape(n, len(sk), 3),
        fps=fps,
    )


_SLIDING = []


def _sliding_skeleton():
    """The figure of a capture whose joints below the root slide (position channels)."""
    if not _SLIDING:
        _SLIDING.append(read_bvh(BVH / "six_channels_everywhere.bvh").film.skeleton)
    return _SLIDING[0]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(film=films())
def test_anything_written_reads_back(tmp_path, film):
    path = tmp_path / "f.film"
    save_film(film, path)
    back = load_film(path)
    assert np.array_equal(back.roots, film.roots) and np.array_equal(back.angles, film.angles)
    if film.shifts is not None:
        assert np.array_equal(back.shifts, film.shifts)
    bvh = tmp_path / "f.bvh"
    bvh.unlink(missing_ok=True)  # tmp_path is shared by hypothesis's examples
    try:
        save_bvh(film, bvh)
    except SaveError as e:  # only what the BVH reader would refuse is refused, and said so
        assert "would refuse" in str(e) and not bvh.exists()
        return
    again = read_bvh(bvh).film
    assert np.isfinite(again.roots).all() and np.isfinite(again.angles).all()
    assert np.allclose(again.roots, film.roots, rtol=0, atol=max(1e-6, 1e-15 * C))


def test_figure_and_path_files_use_the_same_limit():
    from aohm.io.figure import build_skeleton
    from aohm.io.path_file import parse_paths

    lines = (DATA_DIR / "joint.file").read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:1] == ["tip"])
    lines[k] = "    tip 0 1e13 0"
    with pytest.raises(FormatError) as e:
        build_skeleton("\n".join(lines), "far.file")
    assert e.value.line == k + 1 and f"beyond ±{C:g}" in e.value.message
    j = next(i for i, ln in enumerate(lines) if ln.split()[:1] == ["motion"])
    lines[k] = "    tip 0 1 0"
    lines.insert(j + 1, "    flexion-phi 1e200")
    with pytest.raises(FormatError) as e:
        build_skeleton("\n".join(lines), "turns.file")
    assert e.value.line == j + 2 and f"beyond ±{A:g}°" in e.value.message
    text = (
        "AOHM-PATH 1\npath LANKLE from 1\n  start tangent 0 0 0\n  point 0 1e13 0 tangent 0 0 0\n  end tangent 0 0 0\n"
    )
    with pytest.raises(FormatError) as e:
        parse_paths(text, "far.path", default_skeleton())
    assert e.value.line == 4 and f"beyond ±{C:g}" in e.value.message


# --- found by the fuzz round trip: a film of 4.9e-324 fps was read, and written as 'Frame Time: inf'
@pytest.mark.parametrize("fps", ["4.9e-324", "0.0009", "10001"])
def test_a_frame_rate_outside_the_range_is_refused_by_the_film_reader(fps):
    lines = (ROOT / "films" / "wave.film").read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("fps "))
    lines[k] = f"fps {fps}"
    with pytest.raises(FormatError) as e:
        parse_film("\n".join(lines), "slow.film")
    assert e.value.line == k + 1 and "frames per second" in e.value.message


@pytest.mark.parametrize("frame_time", ["1e300", "1000.001", "0.00009"])
def test_a_frame_time_outside_the_range_is_refused_by_the_bvh_reader(frame_time):
    text = (BVH / "branching.bvh").read_text()
    lines = text.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("Frame Time:"))
    lines[k] = f"Frame Time: {frame_time}"
    with pytest.raises(FormatError) as e:
        parse_bvh("\n".join(lines) + "\n", "slow.bvh")
    assert e.value.line == k + 1


def test_frame_rates_at_the_ends_of_the_range_round_trip_through_bvh(tmp_path):
    for fps in (policy.MIN_FPS, policy.MAX_FPS):
        sk = default_skeleton()
        film = Film(sk, np.zeros((2, 3)), np.tile(sk.rest_state, (2, 1, 1)), np.ones(2, bool), fps=fps)
        save_bvh(film, tmp_path / "f.bvh")
        assert read_bvh(tmp_path / "f.bvh").film.fps == pytest.approx(fps, rel=1e-12)
    film.fps = 4.9e-324
    with pytest.raises(SaveError, match="fps"):
        save_film(film, tmp_path / "f.film")
