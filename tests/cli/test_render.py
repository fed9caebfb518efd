"""``aohm render``: every output kind, the options, and bad input → message, exit 2, no file."""

import pytest

from aohm import DATA_DIR
from aohm.cli import main

FILM = str(DATA_DIR.parent / "films" / "wave.film")


@pytest.fixture(autouse=True)
def _gl():
    from aohm.render.offscreen import RenderError, standalone_context

    try:
        standalone_context()
    except RenderError as e:
        pytest.skip(str(e))


def test_png_of_one_frame(tmp_path, capsys):
    out = tmp_path / "a.png"
    assert main(["render", FILM, "-o", str(out), "--size", "160x120", "--frame", "2"]) == 0
    import imageio.v3 as iio

    assert iio.imread(out).shape == (120, 160, 3)
    assert "wrote 1 picture" in capsys.readouterr().out


def test_the_same_film_renders_to_identical_pngs(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    for out in (a, b):
        assert main(["render", FILM, "-o", str(out), "--size", "160x120", "--onion", "--path", "RWRIST"]) == 0
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("suffix", [".gif", ".mp4"])
def test_animations_have_the_films_frame_count_and_rate(tmp_path, suffix, capsys):
    import imageio.v2 as iio2
    import imageio.v3 as iio

    out = tmp_path / f"a{suffix}"
    assert main(["render", FILM, "-o", str(out), "--size", "96x64", "--view", "front"]) == 0
    if suffix == ".gif":
        assert iio.imread(out, index=None).shape[0] == 5
        assert iio.immeta(out)["duration"] == 40  # 25 fps
    else:
        r = iio2.get_reader(out)
        assert r.count_frames() == 5 and r.get_meta_data()["fps"] == pytest.approx(25)
        r.close()
    assert "rendering frame 5/5" in capsys.readouterr().err  # the progress line


def test_a_wide_onion_skin_shows_every_frame_of_the_film(tmp_path):
    import imageio.v3 as iio

    a, b = tmp_path / "a.png", tmp_path / "b.png"
    assert main(["render", FILM, "-o", str(a), "--frame", "1", "--onion", "1", "--view", "front", "--quiet"]) == 0
    assert main(["render", FILM, "-o", str(b), "--frame", "1", "--onion", "9", "--view", "front", "--quiet"]) == 0
    # frame 2 bends the elbow to 60°, frame 3 to 20°: only the wide skin shows frame 3 too
    assert (iio.imread(a) != iio.imread(b)).any()


def test_folder_of_numbered_pngs_loads_back(tmp_path):
    from aohm.io.raster import load_raster

    out = tmp_path / "frames"
    assert (
        main(
            [
                "render",
                FILM,
                "-o",
                str(out),
                "--size",
                "64x48",
                "--view",
                "side",
                "--perspective",
                "--scale",
                "150",
                "--quiet",
            ]
        )
        == 0
    )
    film = load_raster(out)
    assert len(film) == 5 and film.fps == 25 and film.frames.shape[1:] == (48, 64, 3)
    assert not (film.frames[0] == film.frames[1]).all()


@pytest.mark.parametrize(
    "args,message",
    [
        (["--view", "back"], "unknown view 'back'"),
        (["--size", "0x0"], "too small"),
        (["--size", "100000x100000"], "too large"),
        (["--size", "big"], "WIDTHxHEIGHT"),
        (["--frame", "9"], "frame 9 does not exist"),
        (["--path", "ELBOW"], "unknown joint 'ELBOW'"),
        (["--scale", "0"], "SCALE"),
        (["--onion", "-1"], "--onion takes"),
    ],
)
def test_bad_arguments_exit_2_with_a_message_and_no_file(tmp_path, capsys, args, message):
    out = tmp_path / "a.gif"
    assert main(["render", FILM, "-o", str(out), *args]) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_unwritable_output_exits_2_and_leaves_nothing(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["render", FILM, "-o", str(blocker / "a.png")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["render", FILM, "-o", str(tmp_path / "a.doc")]) == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_no_opengl_is_a_message_not_a_traceback(tmp_path, capsys, monkeypatch):
    import moderngl

    import aohm.render.offscreen as off

    def broken(*a, **k):
        raise Exception("no EGL display")

    monkeypatch.setattr(off, "_CONTEXT", None)
    monkeypatch.setattr(moderngl, "create_standalone_context", broken)
    assert main(["render", FILM, "-o", str(tmp_path / "a.png")]) == 2
    assert "OpenGL is not available" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_gif_of_a_120_fps_film_draws_every_third_frame_and_says_so(tmp_path, capsys):
    import numpy as np
    from PIL import Image, ImageSequence

    from aohm.interp import inbetween
    from aohm.io.film import load_film, save_film

    film, _ = inbetween(load_film(DATA_DIR.parent / "films" / "wave.film"), 3)
    film.fps = 120.0
    save_film(film, tmp_path / "fast.film")
    out = tmp_path / "fast.gif"
    assert main(["render", str(tmp_path / "fast.film"), "-o", str(out), "--size", "96x72", "--quiet"]) == 0
    said = capsys.readouterr().out
    shown = -(-len(film) // 3)
    assert f"wrote {shown} pictures" in said and f"every 3rd frame of {len(film)}" in said
    with Image.open(out) as im:
        delays = [f.info["duration"] for f in ImageSequence.Iterator(im)]
    assert len(delays) == shown and min(delays) >= 20
    assert abs(sum(delays) / 1000 - shown * 3 / 120) <= 0.005 + 1e-9
    assert np.isclose(1000 * shown / sum(delays), 40, rtol=0.1)
