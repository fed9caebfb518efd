"""Raster films (thesis App. B: SAVE-FILM of a film "in the form of images", LOAD-RASTER).

A raster film is a sequence of pictures with a frame rate, written and read in four forms,
chosen by the output path:

- ``NAME.png``  one picture;
- ``DIR`` (no suffix, or an existing folder): numbered pictures ``frame_0001.png`` … and a
  small text file ``film.raster`` giving the frame rate (docs/formats.md);
- ``NAME.gif``  an animated GIF, looping, at the film's own speed: GIF counts in 1/100 s and
  plays at most 50 pictures a second (``gif_step``), so a faster film keeps every k-th frame;
- ``NAME.mp4``  H.264 video through the ffmpeg that imageio-ffmpeg ships.

Pictures are lossy stand-ins for a film: they drop the joint states, so a raster film can be
played back but not edited. Writing is atomic: the pictures go to a temporary file or folder
beside the target, which replaces the target only when every frame is written, so a failed
render leaves no partial file and an older target untouched.
"""

from __future__ import annotations

import math
import os
import re
import shutil
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from aohm.errors import AohmError, FormatError, FrameNumberError
from aohm.io.atomic import SaveError, give_usual_mode, hold, lock, remove_stale_temporaries
from aohm.io.header import Header
from aohm.io.registry import RASTER_SUFFIXES
from aohm.io.text import fmt_number

# imageio, Pillow and imageio-ffmpeg are imported in the functions that use them, on purpose:
# every `aohm` command loads this module (through the CLI's imports), and the three would add
# some 40-90 ms (python -X importtime) to a start-up of 300-580 ms that draws no picture.

MANIFEST = "film.raster"
#: the manifest's first line; its readers skip lines they do not know, so later versions read too
RASTER_HEADER = Header("AOHM-RASTER", 1, "raster manifest")
FRAME_PATTERN = "frame_{:04d}.png"
_NUMBER = re.compile(r"(\d+)\.png$", re.IGNORECASE)


def raster_kind(path) -> str:
    """'png' | 'gif' | 'mp4' | 'folder' for an output path."""
    p = Path(path)
    suffix = p.suffix.lower()
    if p.is_dir() or str(path).endswith(os.sep) or suffix == "":
        return "folder"
    if suffix in RASTER_SUFFIXES:
        return suffix[1:]
    raise AohmError(f"{path}: cannot write pictures of kind {suffix!r} "
                    f"(use .png, .gif, .mp4 or a folder for numbered PNGs)")


@dataclass
class RasterFilm:
    """Pictures (N, H, W, 3) uint8 with their frame rate, for playback."""

    frames: np.ndarray
    fps: float
    source: str = ""

    def __len__(self) -> int:
        return len(self.frames)

    def frame(self, number: int) -> np.ndarray:
        """Picture of frame ``number`` (1-based)."""
        if not 1 <= number <= len(self):
            raise FrameNumberError(f"frame {number} does not exist: the raster film has frames 1 to {len(self)}")
        return self.frames[number - 1]


# --- writing -------------------------------------------------------------------------------

def write_raster(frames: Iterable[np.ndarray], path, fps: float = 25.0,
                 progress: Callable[[int], None] | None = None) -> int:
    """Write pictures (H, W, 3) uint8 to ``path`` in the form its name asks for; returns the
    number of frames written. A ``.png`` takes exactly one picture."""
    kind = raster_kind(path)
    path = Path(path)
    if not np.isfinite(fps) or fps <= 0:
        raise AohmError(f"frame rate must be positive, not {fps}")
    parent = path.parent if kind != "folder" else path.resolve().parent
    if not parent.is_dir():
        raise SaveError(f"{path}: the folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise SaveError(f"{path}: cannot write in {parent} (permission denied)")
    if kind == "folder":
        return _write_folder(frames, path, fps, progress)
    tmp = None
    fd = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=parent)
        lock(fd)  # held while the pictures are written: not a stale temporary
        n = {"png": _write_png, "gif": _write_gif, "mp4": _write_mp4}[kind](frames, tmp, fps, progress)
        give_usual_mode(tmp, path)
        os.replace(tmp, path)
    except BaseException as e:
        if tmp is not None:
            _remove(tmp)
        if isinstance(e, OSError):
            raise SaveError(f"{path}: cannot write: {e.strerror or e}") from None
        raise
    finally:
        if fd is not None:
            os.close(fd)
    remove_stale_temporaries(path, (path.suffix,), f".{path.name}.")  # what killed exports left
    return n


def _remove(p) -> None:
    try:
        os.unlink(p)
    except OSError:
        pass


def _counted(frames, progress):
    for k, f in enumerate(frames, 1):
        yield np.ascontiguousarray(f, np.uint8)
        if progress:
            progress(k)


def _write_png(frames, tmp, fps, progress) -> int:
    import imageio.v3 as iio  # deferred: heavy, see the note under the imports

    it = iter(_counted(frames, progress))
    first = next(it, None)
    if first is None:
        raise AohmError("no picture to write")
    if next(it, None) is not None:
        raise AohmError("a .png holds one picture: give one frame, or write a .gif, .mp4 or a folder")
    iio.imwrite(tmp, first, extension=".png")
    return 1


#: The most pictures a second a GIF plays as written: browsers and viewers show a delay under
#: 2/100 s (1/100 s is the step below) as 1/10 s, so a 120 fps GIF played at a tenth of its speed.
GIF_MAX_FPS = 50


def gif_step(fps: float) -> int:
    """A GIF of a film at ``fps`` keeps every k-th frame: the least k at most :data:`GIF_MAX_FPS`
    pictures a second need."""
    return max(1, math.ceil(fps / GIF_MAX_FPS - 1e-9))


def gif_delay(m: int, fps: float) -> int:
    """Picture m's delay (ms, a multiple of 10) in a GIF showing ``fps`` pictures a second: the
    film's times rounded to 1/100 s as a running total, so the delays add up to the film's
    length (30 fps: 30, 30, 40 ms…; 30 ms each played it 11 % fast)."""
    def cs(k):
        return math.floor(100.0 * k / fps + 0.5)
    return 10 * max(cs(m + 1) - cs(m), 2)


def gif_note(path, frames: int, fps: float, written: int) -> str:
    """Why a GIF holds fewer pictures than its film has frames, for the message that says what
    was written (empty for anything else)."""
    if raster_kind(path) != "gif" or written <= 1 or written >= frames:
        return ""
    k = gif_step(fps)
    nth = f"{k}{'th' if 10 <= k % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(k % 10, 'th')}"
    return f" (every {nth} frame of {frames}: a GIF plays at most {GIF_MAX_FPS} pictures a second)"


def _write_gif(frames, tmp, fps, progress) -> int:
    from PIL import Image  # deferred: heavy, see the note under the imports

    count = 0
    step = gif_step(fps)       # 1 unless the caller passed a film faster than a GIF plays
    shown_fps = fps / step

    def pictures():
        nonlocal count
        for n, f in enumerate(_counted(frames, progress)):
            if n % step:
                continue
            picture = Image.fromarray(f)
            picture.info["duration"] = gif_delay(count, shown_fps)   # Pillow reads each picture's own
            count += 1
            yield picture

    it = pictures()
    first = next(it, None)
    if first is None:
        raise AohmError("no picture to write")
    # Pillow merges consecutive identical pictures (the film exporter captions each frame with
    # its number, so none are identical). The rest of the film streams in as Pillow asks for
    # it, not held as RGB all at once.
    first.save(tmp, format="GIF", save_all=True, append_images=it, loop=0)
    return count


def _write_mp4(frames, tmp, fps, progress) -> int:
    import imageio_ffmpeg  # deferred: heavy, see the note under the imports

    writer = None
    n = 0
    try:
        for f in _counted(frames, progress):
            h, w = f.shape[:2]
            if writer is None:
                # yuv420p needs even sides: pad odd ones by repeating the last row/column
                size = (w + w % 2, h + h % 2)
                writer = imageio_ffmpeg.write_frames(
                    tmp, size, fps=fps, codec="libx264", pix_fmt_in="rgb24", pix_fmt_out="yuv420p",
                    macro_block_size=1, quality=None, ffmpeg_log_level="error",
                    output_params=["-preset", "veryfast", "-crf", "20"])
                writer.send(None)
            if w % 2 or h % 2:
                f = np.pad(f, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
            writer.send(np.ascontiguousarray(f))
            n += 1
    finally:
        if writer is not None:
            writer.close()
    if not n:
        raise AohmError("no picture to write")
    return n


def _write_folder(frames, path: Path, fps, progress) -> int:
    import imageio.v3 as iio  # deferred: heavy, see the note under the imports

    if path.exists() and not path.is_dir():
        raise SaveError(f"{path}: exists and is not a folder")
    parent = path.resolve().parent
    tmp = None
    held = []
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent))
        held.append(hold(tmp))  # locked while written: not a stale temporary
        n = 0
        for n, f in enumerate(_counted(frames, progress), 1):
            iio.imwrite(tmp / FRAME_PATTERN.format(n), f, extension=".png")
        if not n:
            raise AohmError("no picture to write")
        (tmp / MANIFEST).write_text(f"{RASTER_HEADER.line}\nfps {fmt_number(fps)}\nframes {n}\npattern {FRAME_PATTERN}\n")
        if not path.exists():
            give_usual_mode(tmp, path, directory=True)
            os.replace(tmp, path)
            tmp = None
            _release(held)
            remove_stale_temporaries(path.resolve(), (".tmp", ".old"), f".{path.name}.")
            return n
        # an existing folder keeps its other files (copied into the new one) but none of its
        # old numbered frames, so it holds exactly this film; then two renames swap the
        # folders, and the old one goes only once the new one is in place
        for old in path.iterdir():
            if old.name in (MANIFEST,) or re.fullmatch(r"frame_\d+\.png", old.name) or (tmp / old.name).exists():
                continue
            if old.is_dir() and not old.is_symlink():
                shutil.copytree(old, tmp / old.name, symlinks=True)
            else:
                shutil.copy2(old, tmp / old.name, follow_symlinks=False)
        shutil.copymode(path, tmp)
        aside = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".old", dir=parent))
        aside.rmdir()  # a free name beside the target
        held.append(hold(path))  # the old folder, locked before it becomes the aside
        os.replace(path, aside)
        try:
            os.replace(tmp, path)
        except BaseException:
            os.replace(aside, path)
            raise
        tmp = None
        shutil.rmtree(aside, ignore_errors=True)
        _release(held)
        remove_stale_temporaries(path.resolve(), (".tmp", ".old"), f".{path.name}.")  # what killed exports left
        return n
    except BaseException as e:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(e, OSError):
            raise SaveError(f"{path}: cannot write: {e.strerror or e}") from None
        raise
    finally:
        _release(held)


def _release(held: list) -> None:
    while held:
        fd = held.pop()
        if fd >= 0:
            try:
                os.close(fd)
            except OSError:
                pass


# --- reading (LOAD-RASTER) -----------------------------------------------------------------

def load_raster(path, progress=None) -> RasterFilm:
    """Read a numbered PNG folder, a GIF, an MP4 or a single PNG back as pictures. ``progress``
    is accepted for the registry's sake (the pictures are read in one go)."""
    p = Path(path)
    if not p.exists():
        raise FormatError(p, None, "no such file or folder")
    try:
        if p.is_dir():
            return _read_folder(p)
        suffix = p.suffix.lower()
        if suffix == ".png":
            import imageio.v3 as iio  # deferred: heavy, see the note under the imports

            return RasterFilm(_rgb(iio.imread(p))[None], 25.0, str(p))
        if suffix == ".gif":
            return _read_gif(p)
        if suffix == ".mp4":
            return _read_mp4(p)
    except (FormatError, AohmError):
        raise
    except Exception as e:
        raise FormatError(p, None, f"cannot read the pictures: {e}") from None
    raise FormatError(p, None, "not a raster film (expected a folder of PNGs, .png, .gif or .mp4)")


def _rgb(img) -> np.ndarray:
    img = np.asarray(img)
    if img.ndim == 2:
        img = np.repeat(img[..., None], 3, axis=-1)
    return np.ascontiguousarray(img[..., :3].astype(np.uint8))


def _read_folder(p: Path) -> RasterFilm:
    import imageio.v3 as iio  # deferred: heavy, see the note under the imports

    numbered = []
    for f in p.iterdir():
        m = _NUMBER.search(f.name)
        if m and not f.name.startswith("."):
            numbered.append((int(m.group(1)), f))
    if not numbered:
        raise FormatError(p, None, "the folder holds no numbered PNG pictures")
    numbered.sort()
    pics = [_rgb(iio.imread(f)) for _, f in numbered]
    if len({x.shape for x in pics}) != 1:
        raise FormatError(p, None, "the pictures in the folder differ in size")
    fps = 25.0
    manifest = p / MANIFEST
    if manifest.is_file():
        for k, line in enumerate(manifest.read_text().splitlines(), 1):
            parts = line.split()
            if len(parts) == 2 and parts[0] == "fps":
                try:
                    fps = float(parts[1])
                except ValueError:
                    fps = float("nan")
                if not (np.isfinite(fps) and 0 < fps <= 10000):
                    raise FormatError(manifest, k, f"fps must be a positive number of frames per second, "
                                                   f"not {parts[1]!r}")
    return RasterFilm(np.stack(pics), fps, str(p))


def _read_gif(p: Path) -> RasterFilm:
    from PIL import Image, ImageSequence  # deferred: heavy, see the note under the imports

    with Image.open(p) as im:
        pics, durations = [], []
        for fr in ImageSequence.Iterator(im):
            pics.append(np.asarray(fr.convert("RGB")))
            durations.append(fr.info.get("duration", 40) or 40)
    fps = 1000.0 * len(durations) / float(np.sum(durations))   # delays vary by 1/100 s (gif_delay)
    return RasterFilm(np.stack(pics), fps, str(p))


def _read_mp4(p: Path) -> RasterFilm:
    import imageio_ffmpeg  # deferred: heavy, see the note under the imports

    reader = imageio_ffmpeg.read_frames(str(p))
    meta = reader.__next__()
    w, h = meta["size"]
    pics = [np.frombuffer(b, np.uint8).reshape(h, w, 3) for b in reader]
    if not pics:
        raise FormatError(p, None, "the video holds no frames")
    return RasterFilm(np.stack(pics), float(meta["fps"]), str(p))
