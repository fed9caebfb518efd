"""Raster films: PNG, numbered PNG folders, GIF and MP4 written atomically and read back."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aohm.errors import AohmError, FormatError
from aohm.io.atomic import SaveError
from aohm.io.raster import PARTIAL, GIF_MAX_FPS, MANIFEST, gif_delay, gif_step, load_raster, raster_kind, write_raster


def pictures(n=6, h=32, w=48):
    rng = np.random.default_rng(n)
    base = rng.integers(0, 255, (h, w, 3), dtype=np.uint8)
    return [np.roll(base, 3 * k, axis=1) for k in range(n)]


def test_kind_by_name(tmp_path):
    assert raster_kind(tmp_path / "a.png") == "png"
    assert raster_kind(tmp_path / "a.GIF") == "gif"
    assert raster_kind(tmp_path / "film") == "folder"
    assert raster_kind(tmp_path) == "folder"
    with pytest.raises(AohmError, match="'.txt'"):
        raster_kind(tmp_path / "a.txt")


def test_folder_round_trip_is_lossless(tmp_path):
    pics = pictures()
    out = tmp_path / "film"
    assert write_raster(pics, out, fps=12.5) == 6
    assert sorted(p.name for p in out.iterdir())[:2] == ["film.raster", "frame_0001.png"]
    back = load_raster(out)
    assert back.fps == 12.5 and len(back) == 6
    assert np.array_equal(back.frames, np.stack(pics))
    assert np.array_equal(back.frame(2), pics[1])


def test_rewriting_a_folder_drops_frames_of_the_older_longer_film(tmp_path):
    out = tmp_path / "film"
    write_raster(pictures(6), out)
    (out / "notes.txt").write_text("mine")
    write_raster(pictures(3), out)
    assert len(load_raster(out)) == 3 and (out / "notes.txt").read_text() == "mine"


def test_gif_keeps_frame_count_and_rate(tmp_path):
    import imageio.v3 as iio

    out = tmp_path / "a.gif"
    write_raster(pictures(), out, fps=25)
    assert iio.imread(out, index=None).shape[0] == 6
    assert iio.immeta(out)["duration"] == 40
    back = load_raster(out)
    assert len(back) == 6 and back.fps == pytest.approx(25)


def gif_delays(path) -> list[int]:
    from PIL import Image, ImageSequence

    with Image.open(path) as im:
        return [f.info["duration"] for f in ImageSequence.Iterator(im)]


@given(st.floats(0.5, 240.0), st.integers(1, 400))
def test_gif_delays_add_up_to_the_film_and_none_is_too_short_to_play(fps, frames):
    step = gif_step(fps)
    shown = -(-frames // step)
    delays = [gif_delay(m, fps / step) for m in range(shown)]
    assert fps / step <= GIF_MAX_FPS and (step == 1 or fps / (step - 1) > GIF_MAX_FPS)  # the least k
    assert min(delays) >= 20 and all(d % 10 == 0 for d in delays)
    # the running total is the film's time at each shown picture, to the GIF's 1/100 s
    assert abs(sum(delays) / 1000 - shown * step / fps) <= 0.005 + 1e-9


def test_a_gif_of_a_fast_film_keeps_every_kth_frame_at_the_film_s_speed(tmp_path):
    out = tmp_path / "fast.gif"
    assert write_raster(pictures(12), out, fps=120) == 4  # every 3rd: 40 pictures a second
    delays = gif_delays(out)
    assert delays == [30, 20, 30, 20] and sum(delays) == 100  # 12 frames at 120 fps: 0.1 s
    assert load_raster(out).fps == pytest.approx(40)
    write_raster(pictures(9), tmp_path / "thirty.gif", fps=30)
    assert gif_delays(tmp_path / "thirty.gif") == [30, 40, 30] * 3  # 0.3 s, not 0.27
    assert load_raster(tmp_path / "thirty.gif").fps == pytest.approx(30)


def test_mp4_keeps_frame_count_and_rate(tmp_path):
    import imageio.v2 as iio2

    out = tmp_path / "a.mp4"
    write_raster(pictures(8, 33, 47), out, fps=10)  # odd sides are padded for yuv420p
    reader = iio2.get_reader(out)
    assert reader.get_meta_data()["fps"] == pytest.approx(10)
    assert reader.count_frames() == 8
    reader.close()
    back = load_raster(out)
    assert len(back) == 8 and back.frames.shape[1:] == (34, 48, 3)


def test_a_png_holds_one_picture(tmp_path):
    with pytest.raises(AohmError, match="one picture"):
        write_raster(pictures(2), tmp_path / "a.png")
    assert list(tmp_path.iterdir()) == []
    write_raster(pictures(1), tmp_path / "a.png")
    assert np.array_equal(load_raster(tmp_path / "a.png").frames[0], pictures(1)[0])


@pytest.mark.parametrize("name", ["a.gif", "a.mp4", "a.png", "folder"])
def test_a_failed_render_leaves_no_file_and_the_old_one_untouched(tmp_path, name):
    out = tmp_path / name
    if name != "folder":
        out.write_bytes(b"old")

    def failing():
        yield pictures(1)[0]
        raise RuntimeError("the renderer broke")

    with pytest.raises(RuntimeError):
        write_raster(failing(), out)
    left = sorted(p.name for p in tmp_path.iterdir())
    assert left == ([] if name == "folder" else [name])
    if name != "folder":
        assert out.read_bytes() == b"old"


def test_unwritable_places_are_refused(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(SaveError, match="does not exist"):
        write_raster(pictures(1), blocker / "a.png")
    with pytest.raises(SaveError, match="not a folder"):
        write_raster(pictures(2), blocker)


def test_loading_what_is_not_a_raster_film(tmp_path):
    with pytest.raises(FormatError, match="no such"):
        load_raster(tmp_path / "missing.gif")
    (tmp_path / "empty").mkdir()
    with pytest.raises(FormatError, match="no numbered PNG"):
        load_raster(tmp_path / "empty")
    bad = tmp_path / "bad.gif"
    bad.write_text("not a gif")
    with pytest.raises(FormatError, match="cannot read"):
        load_raster(bad)
    folder = tmp_path / "f"
    write_raster(pictures(2), folder)
    (folder / MANIFEST).write_text("AOHM-RASTER 1\nfps fast\n")
    with pytest.raises(FormatError, match="film.raster:2"):
        load_raster(folder)


def test_rewriting_a_folder_that_fails_at_the_swap_leaves_the_old_film_whole(tmp_path, monkeypatch):
    import aohm.io.raster as raster

    out = tmp_path / "film"
    old = pictures(4)
    write_raster(old, out)
    (out / "notes.txt").write_text("mine")
    real, calls = raster.os.replace, []

    def flaky(a, b):
        calls.append((a, b))
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        return real(a, b)

    monkeypatch.setattr(raster.os, "replace", flaky)
    with pytest.raises(SaveError):
        write_raster(pictures(3, h=16), out)
    monkeypatch.setattr(raster.os, "replace", real)
    back = load_raster(out)
    assert np.array_equal(back.frames, np.stack(old)) and (out / "notes.txt").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["film"]


@pytest.mark.parametrize("fps", ["0", "-5", "nan", "inf", "many"])
def test_a_bad_frame_rate_in_film_raster_is_a_format_error(tmp_path, fps):
    out = tmp_path / "film"
    write_raster(pictures(2), out)
    (out / MANIFEST).write_text(f"AOHM-RASTER 1\nfps {fps}\nframes 2\n")
    with pytest.raises(FormatError) as e:
        load_raster(out)
    assert e.value.line == 2


def test_an_exact_frame_rate_survives_the_folder(tmp_path):
    out = tmp_path / "film"
    write_raster(pictures(2), out, fps=1 / 3)
    assert load_raster(out).fps == 1 / 3


@pytest.mark.parametrize("name", ["walk.gif", "walk.png", "frames"])
def test_the_next_export_removes_what_killed_exports_left(tmp_path, name):
    """Stale temporaries of a target go with its next successful save; a temporary a
    running export holds (locked) stays."""
    import fcntl
    import os

    target = tmp_path / name
    if name == "frames":
        # what a killed export leaves: a temporary with its marker, an old film set aside
        stale = [tmp_path / f".{name}.abcd1234.tmp", tmp_path / f".{name}.efgh5678.old"]
        for d, mark in zip(stale, [(PARTIAL, ""), (MANIFEST, "AOHM-RASTER 1\nfps 10\n")]):
            d.mkdir()
            (d / "frame_0001.png").write_bytes(b"half")
            (d / mark[0]).write_text(mark[1])
        busy = tmp_path / f".{name}.busy0000.tmp"
        busy.mkdir()
    else:
        suffix = target.suffix
        stale = [tmp_path / f".{name}.abcd1234{suffix}"]
        stale[0].write_bytes(b"half a picture")
        busy = tmp_path / f".{name}.busy0000{suffix}"
        busy.write_bytes(b"being written")
    other = tmp_path / ".other.gif.abcd1234.gif"
    other.write_bytes(b"another target's")
    fd = os.open(busy, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        write_raster(pictures(1 if name.endswith(".png") else 3), target, 10)
    finally:
        os.close(fd)
    assert not any(p.exists() for p in stale)
    assert busy.exists() and other.exists() and target.exists()
