"""Pictures and video on a full disk and behind paths that look like URLs: one line on every error, the old file kept, and no path ever opened as a URL."""

from __future__ import annotations

import os
import resource
import signal
import socket
import subprocess
import sys
import threading

import numpy as np
import pytest

from aohm import DATA_DIR
from aohm.errors import AohmError
from aohm.io.raster import load_raster, write_raster
from aohm.io.video import local_url

ROOT = DATA_DIR.parent
WAVE = ROOT / "films" / "wave.film"
KINDS = ["out.png", "out.gif", "out.mp4", "outdir"]


def _pictures(n=3, h=24, w=32):
    return [np.full((h, w, 3), 40 * k, np.uint8) for k in range(n)]


def _render_with_a_file_size_limit(target, limit: int):
    """``aohm render`` where no file may grow past ``limit`` bytes (what a full disk does to a
    write, without needing one): EFBIG instead of ENOSPC, the same paths through the code."""

    def pre():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), *sys.path])}
    return subprocess.run(
        [sys.executable, "-m", "aohm", "render", str(WAVE), "-o", str(target), "--quiet"],
        preexec_fn=pre,
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )


def _old(target):
    if target.suffix:
        target.write_bytes(b"the old file")
    else:
        write_raster(_pictures(2), target)


def _is_old(target) -> bool:
    if target.suffix:
        return target.read_bytes() == b"the old file"
    return len(load_raster(target)) == 2


@pytest.mark.parametrize("name", KINDS)
def test_a_full_disk_is_one_line_exit_2_and_the_old_file_kept(tmp_path, name):
    target = tmp_path / name
    _old(target)
    before = sorted(p.name for p in tmp_path.iterdir())
    r = _render_with_a_file_size_limit(target, 3000)
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("aohm: ") and "cannot write" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and "Exception ignored" not in r.stderr and r.stdout == ""
    assert _is_old(target)
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # no temporary left


def _small_tmpfs(folder):
    folder.mkdir()
    try:
        r = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(folder)], capture_output=True, timeout=30
        )
    except (OSError, subprocess.TimeoutExpired):
        return False
    return r.returncode == 0


@pytest.mark.parametrize("name", KINDS)
def test_a_really_full_disk_is_one_line_too(tmp_path, name):
    disk = tmp_path / "disk"
    if not _small_tmpfs(disk):
        pytest.skip("mounting a small tmpfs needs root (the file-size limit test covers the same code)")
    try:
        target = disk / name
        _old(target)
        st = os.statvfs(disk)
        with open(disk / "filler", "wb") as f:  # leave a few kB: the render starts, then the disk is full
            f.write(b"\1" * max(0, st.f_bavail * st.f_frsize - 12 * 1024))
        env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), *sys.path])}
        r = subprocess.run(
            [sys.executable, "-m", "aohm", "render", str(ROOT / "films" / "walk.film"), "-o", str(target), "--quiet"],
            capture_output=True,
            text=True,
            env=env,
            timeout=300,
        )
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and "No space left" in r.stderr, r.stderr
        assert _is_old(target)
    finally:
        subprocess.run(["umount", str(disk)], capture_output=True, timeout=30)


# --- item 5: local files only --------------------------------------------------------------------
class _Listener:
    """A local TCP listener that counts the connections it gets: it must get none."""

    def __init__(self):
        self.sock = socket.socket()
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(8)
        self.sock.settimeout(0.2)
        self.port = self.sock.getsockname()[1]
        self.connections = 0
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while not self.stop.is_set():
            try:
                conn, _ = self.sock.accept()
            except OSError:
                continue
            self.connections += 1
            conn.close()

    def close(self):
        self.stop.set()
        self.thread.join(5)
        self.sock.close()


@pytest.fixture
def listener():
    lst = _Listener()
    yield lst
    lst.close()


@pytest.mark.parametrize("name", ["x.mp4", "x.gif", "x.png", "frames"])
def test_a_folder_named_http_colon_is_a_folder_not_a_url(tmp_path, monkeypatch, listener, name):
    monkeypatch.chdir(tmp_path)
    relative = f"http:/127.0.0.1:{listener.port}/{name}"
    os.makedirs(os.path.dirname(relative))
    pics = _pictures(1 if name.endswith(".png") else 3)
    write_raster(pics, relative, fps=10)  # ffmpeg's output: a file here, not an upload
    back = load_raster(relative)  # ffmpeg's input: this file, not an HTTP GET
    assert len(back) == len(pics) and back.frames.shape[1:] == pics[0].shape
    assert listener.connections == 0


def test_a_path_given_as_a_url_is_read_as_a_local_name(tmp_path, monkeypatch, listener):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(AohmError, match="no such file"):
        load_raster(f"http://127.0.0.1:{listener.port}/x.mp4")
    assert listener.connections == 0


def test_ffmpeg_gets_absolute_file_paths(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    url = local_url("http:/127.0.0.1:80/x.mp4")
    assert url == "file:" + str(tmp_path / "http:" / "127.0.0.1:80" / "x.mp4")
