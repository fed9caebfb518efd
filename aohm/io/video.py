"""Video through ffmpeg (the one imageio-ffmpeg ships), local files only.

ffmpeg reads any word it is given as a URL when it can: a relative path whose first folder is
named ``http:`` made LOAD-RASTER send an HTTP GET. So every path handed to it is absolute and
``file:``-prefixed, and ``-protocol_whitelist`` allows only files and the pipe the frames go
through: the program never opens a URL, whatever a path looks like.

Writing runs ffmpeg itself (imageio-ffmpeg's writer ignores ffmpeg's exit status: on a full
disk it printed ffmpeg's lines, the command said "wrote" and exited 0, and a truncated video
replaced the old one). ffmpeg's messages go to a temporary file, and a failure is one line, an
error, with the old target untouched (the caller writes to a temporary).
"""

from __future__ import annotations

import os
import subprocess
import tempfile
from fractions import Fraction

from aohm.io.atomic import SaveError

#: what ffmpeg may open: local files, and the pipe the pictures come through
PROTOCOLS = ["-protocol_whitelist", "file,pipe"]


def local_url(path) -> str:
    """``path`` as ffmpeg must get it: 'file:' and the absolute path (never read as a URL)."""
    return "file:" + os.path.abspath(os.fspath(path))


def _ffmpeg() -> str:
    import imageio_ffmpeg  # deferred: heavy (see aohm.io.raster)

    return imageio_ffmpeg.get_ffmpeg_exe()


def _last_words(log, code) -> str:
    try:
        log.seek(0)
        lines = [ln.strip() for ln in log.read().decode("utf-8", "replace").splitlines() if ln.strip()]
    except OSError:
        lines = []
    if not lines:
        return f"ffmpeg stopped with exit status {code}"
    for ln in reversed(lines):  # the reason is usually the last line naming one
        for reason in ("No space left on device", "File too large", "Permission denied", "Disk quota exceeded"):
            if reason in ln:
                return reason
    return lines[-1][-200:]


class VideoWriter:
    """An H.264 video written by ffmpeg from RGB pictures of one size; ``close()`` waits for
    ffmpeg and raises SaveError (one line) if it failed; ``abort()`` stops it."""

    def __init__(self, tmp, target, size: tuple[int, int], fps: float):
        self.target = target
        w, h = size
        rate = Fraction(fps).limit_denominator(1_000_000)
        cmd = [
            _ffmpeg(),
            "-nostdin",
            "-hide_banner",
            "-loglevel",
            "error",
            *PROTOCOLS,
            "-y",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-s",
            f"{w}x{h}",
            "-framerate",
            f"{rate.numerator}/{rate.denominator}",
            "-i",
            "pipe:0",
            "-an",
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            "-preset",
            "veryfast",
            "-crf",
            "20",
            "-f",
            "mp4",
            local_url(tmp),
        ]
        self.log = tempfile.TemporaryFile()
        try:
            self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=self.log)
        except OSError as e:
            self.log.close()
            raise SaveError(f"{target}: cannot start ffmpeg: {e.strerror or e}") from None
        assert self.proc.stdin is not None  # stdin=PIPE
        self.pipe = self.proc.stdin

    def send(self, picture) -> None:
        try:
            self.pipe.write(memoryview(picture).cast("B"))
        except (BrokenPipeError, OSError):  # ffmpeg stopped: its reason is in the log
            code = self.proc.wait()
            raise SaveError(f"{self.target}: cannot write: {_last_words(self.log, code)}") from None

    def close(self) -> None:
        try:
            self.pipe.close()
        except OSError:
            pass
        code = self.proc.wait()
        try:
            if code != 0:
                raise SaveError(f"{self.target}: cannot write: {_last_words(self.log, code)}")
        finally:
            self.log.close()

    def abort(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
        try:
            self.pipe.close()
        except OSError:
            pass
        self.proc.wait()
        self.log.close()


def read_video(path):
    """(pictures as bytes, one per frame; (width, height); fps) of a local video file."""
    import imageio_ffmpeg  # deferred: heavy (see aohm.io.raster)

    reader = imageio_ffmpeg.read_frames(local_url(path), input_params=list(PROTOCOLS))
    try:
        meta = next(reader)
        pictures = list(reader)
    finally:
        reader.close()
    return pictures, tuple(meta["size"]), float(meta["fps"])
