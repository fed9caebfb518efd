"""A raster film into a folder replaces only its own pictures: rendering into
an existing folder whose DIR/mnt was a mount point copied the mounted files into the new DIR,
deleted them from the mounted filesystem and left '.DIR.XXXXXXXX.old/' behind."""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest

from aohm.cli import main
from aohm import DATA_DIR
from aohm.io.atomic import SaveError
from aohm.io.raster import MANIFEST, load_raster, write_raster

WAVE = DATA_DIR.parent / "films" / "wave.film"


def _pictures(n=3, h=16, w=20):
    return [np.full((h, w, 3), 30 * k + 10, np.uint8) for k in range(n)]


def _tree(folder) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_folder_beside_other_files_replaces_only_its_own(tmp_path):
    out = tmp_path / "film"
    write_raster(_pictures(5), out)
    sub = out / "sub"
    sub.mkdir()
    (sub / "keep.txt").write_text("theirs")
    (out / "notes.txt").write_text("mine")
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    (outside / "x.txt").write_text("far")
    (out / "link").symlink_to(outside)
    inode = sub.stat().st_ino
    write_raster(_pictures(2, h=8), out)
    back = load_raster(out)
    assert len(back) == 2 and back.frames.shape[1] == 8  # the old frames 3-5 are gone
    assert sub.stat().st_ino == inode and (sub / "keep.txt").read_text() == "theirs"  # not copied, not moved
    assert (out / "notes.txt").read_text() == "mine" and (outside / "x.txt").read_text() == "far"
    assert (out / "link").is_symlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["elsewhere", "film"]  # no .film.XXXXXXXX.old


def test_a_folder_that_holds_no_raster_film_of_its_own_is_refused(tmp_path, capsys):
    out = tmp_path / "photos"
    out.mkdir()
    (out / "holiday.jpg").write_bytes(b"jpeg")
    (out / "frame_0001.png").write_bytes(b"someone else's numbered picture")
    before = _tree(out)
    with pytest.raises(SaveError, match="did not write"):
        write_raster(_pictures(2), out)
    assert main(["render", str(WAVE), "-o", str(out), "--quiet"]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert _tree(out) == before and sorted(p.name for p in tmp_path.iterdir()) == ["photos"]


def test_an_empty_folder_takes_a_film(tmp_path):
    out = tmp_path / "empty"
    out.mkdir()
    write_raster(_pictures(2), out)
    assert len(load_raster(out)) == 2 and (out / MANIFEST).is_file()


def _mount_tmpfs(folder) -> bool:
    try:
        return (
            subprocess.run(
                ["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(folder)], capture_output=True, timeout=30
            ).returncode
            == 0
        )
    except (OSError, subprocess.TimeoutExpired):
        return False


def test_a_mount_point_inside_the_folder_is_never_touched(tmp_path):
    out = tmp_path / "DIR"
    write_raster(_pictures(3), out)
    mnt = out / "mnt"
    mnt.mkdir()
    if not _mount_tmpfs(mnt):
        pytest.skip("mounting a tmpfs needs root (the subfolder test covers the same code)")
    try:
        (mnt / "mounted.txt").write_text("on another filesystem")
        dev = os.stat(mnt).st_dev
        assert main(["render", str(WAVE), "-o", str(out), "--quiet", "--size", "64x48"]) == 0
        assert os.stat(mnt).st_dev == dev  # still the mount point
        assert (mnt / "mounted.txt").read_text() == "on another filesystem"
        assert len(load_raster(out)) == 5
        assert sorted(p.name for p in tmp_path.iterdir()) == ["DIR"]
    finally:  # wherever the mount ended up (a broken swap moved it into '.DIR.XXXXXXXX.old/')
        with open("/proc/mounts") as f:
            points = [line.split()[1] for line in f if line.split()[1].startswith(str(tmp_path))]
        for point in sorted(points, reverse=True):
            subprocess.run(["umount", point], capture_output=True, timeout=30)
