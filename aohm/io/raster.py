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

import io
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
from aohm.io.bounds import fps_ok
from aohm.io.header import Header
from aohm.io.registry import RASTER_SUFFIXES
from aohm.io.text import fmt_number, read_bytes, read_text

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
    raise AohmError(
        f"{path}: cannot write pictures of kind {suffix!r} (use .png, .gif, .mp4 or a folder for numbered PNGs)"
    )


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


def write_raster(
    frames: Iterable[np.ndarray], path, fps: float = 25.0, progress: Callable[[int], None] | None = None
) -> int:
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
    remove_stale_temporaries(path, (path.suffix,), f".{path.name}.")  # first: at most one is ever left
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=parent)
        lock(fd)  # held while the pictures are written: not a stale temporary
        if kind == "mp4":
            n = _write_mp4(frames, tmp, fps, progress, path)
        else:
            n = {"png": _write_png, "gif": _write_gif}[kind](frames, tmp, fps, progress)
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


def _png_bytes(picture) -> bytes:
    """A picture encoded as PNG in memory: imageio never holds a file of ours, so a full disk is
    our own OSError, said in one line (an imageio plugin left open on a failed write printed 8
    lines of 'Exception ignored in: PluginV3.__del__' at exit)."""
    import imageio.v3 as iio  # deferred: heavy, see the note under the imports

    return iio.imwrite("<bytes>", picture, extension=".png")


def _write_bytes(path, data: bytes) -> None:
    with open(path, "wb") as f:
        f.write(data)


def _write_png(frames, tmp, fps, progress) -> int:
    it = iter(_counted(frames, progress))
    first = next(it, None)
    if first is None:
        raise AohmError("no picture to write")
    if next(it, None) is not None:
        raise AohmError("a .png holds one picture: give one frame, or write a .gif, .mp4 or a folder")
    _write_bytes(tmp, _png_bytes(first))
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
    step = gif_step(fps)  # 1 unless the caller passed a film faster than a GIF plays
    shown_fps = fps / step

    def pictures():
        nonlocal count
        for n, f in enumerate(_counted(frames, progress)):
            if n % step:
                continue
            picture = Image.fromarray(f)
            picture.info["duration"] = gif_delay(count, shown_fps)  # Pillow reads each picture's own
            count += 1
            yield picture

    it = pictures()
    first = next(it, None)
    if first is None:
        raise AohmError("no picture to write")
    # Pillow merges consecutive identical pictures (the film exporter captions each frame with
    # its number, so none are identical). The rest of the film streams in as Pillow asks for
    # it, not held as RGB all at once.
    with open(tmp, "wb") as f:  # our file: Pillow gets no path to open, and its errors are ours
        first.save(f, format="GIF", save_all=True, append_images=it, loop=0)
    return count


def _write_mp4(frames, tmp, fps, progress, target=None) -> int:
    from aohm.io.video import VideoWriter  # ffmpeg on local files only, its failures said (io/video.py)

    writer = None
    n = 0
    try:
        for f in _counted(frames, progress):
            h, w = f.shape[:2]
            if writer is None:
                # yuv420p needs even sides: pad odd ones by repeating the last row/column
                writer = VideoWriter(tmp, target or tmp, (w + w % 2, h + h % 2), fps)
            if w % 2 or h % 2:
                f = np.pad(f, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
            writer.send(np.ascontiguousarray(f))
            n += 1
        if writer is not None:
            done, writer = writer, None
            done.close()  # raises SaveError if ffmpeg failed
    finally:
        if writer is not None:
            writer.abort()
    if not n:
        raise AohmError("no picture to write")
    return n


#: A raster folder being written holds this file until its pictures and manifest are in: with
#: the manifest, what shows a leftover folder is this program's own.
PARTIAL = ".aohm-partial"
_OWN_FILE = re.compile(r"frame_\d{4,}\.png")


def _entries(folder) -> tuple[list[str], list[str]]:
    """(names of the regular files this program writes into a raster folder — numbered frames,
    the manifest, the marker —, names of everything else: other files, folders, mount points,
    symlinks)."""
    own: list[str] = []
    other: list[str] = []
    with os.scandir(folder) as it:
        for e in it:
            mine = (
                (e.name in (MANIFEST, PARTIAL) or _OWN_FILE.fullmatch(e.name))
                and not e.is_symlink()
                and e.is_file(follow_symlinks=False)
            )
            (own if mine else other).append(e.name)
    return own, other


def _has_manifest(folder) -> bool:
    try:
        with open(os.path.join(folder, MANIFEST), "rb") as f:
            return f.read(len(RASTER_HEADER.magic)).decode("ascii", "replace") == RASTER_HEADER.magic
    except OSError:
        return False


def _remove_own_folder(folder) -> bool:
    """Remove a raster folder this program wrote: its own files one by one, then the folder,
    which is then empty. A folder holding anything else (a file it did not write, a folder, a
    mount point), or numbered pictures without this program's marker or manifest, is left
    whole: nothing is ever removed recursively."""
    try:
        own, other = _entries(folder)
        if other or (own and PARTIAL not in own and not _has_manifest(folder)):
            return False
        for name in own:
            os.unlink(os.path.join(folder, name))
        os.rmdir(folder)
        return True
    except OSError:
        return False


def _target_state(path: Path) -> str:
    """How an existing target folder may take a new raster film: 'own' (empty, or only this
    program's frames and manifest: swapped out whole), 'shared' (this program's raster film
    beside files it did not write: only its own files are swapped), or refused with a message
    (a folder that holds no raster film of this program's)."""
    try:
        own, other = _entries(path)
    except OSError as e:
        raise SaveError(f"{path}: cannot look into the folder: {e.strerror or e}") from None
    if not own and not other:
        return "own"
    if not _has_manifest(path):
        shown = ", ".join(sorted(other or own)[:3]) + (
            f" and {len(other or own) - 3} more" if len(other or own) > 3 else ""
        )
        raise SaveError(
            f"{path}: the folder holds files this program did not write ({shown}) and no "
            f"raster film of its own ({MANIFEST}); render into a new or empty folder"
        )
    return "shared" if other else "own"


def _move(names, src: Path, dst: Path, moved: list) -> None:
    for name in names:
        os.replace(src / name, dst / name)
        moved.append((dst / name, src / name))


def _swap_own_files(tmp: Path, path: Path, aside: Path) -> None:
    """Replace the raster film inside ``path`` by the one in ``tmp``, file by file, touching
    nothing else in ``path``: the old frames and manifest go to ``aside``, the new ones in; any
    failure moves everything back (the old film whole)."""
    old_own = [n for n in _entries(path)[0] if n != PARTIAL]
    new_own = [n for n in _entries(tmp)[0] if n != PARTIAL]
    moved: list = []
    try:
        _move(old_own, path, aside, moved)
        _move(new_own, tmp, path, moved)
    except BaseException:
        for done, back in reversed(moved):
            try:
                os.replace(done, back)
            except OSError:
                pass
        raise


def _write_folder(frames, path: Path, fps, progress) -> int:
    if path.is_symlink() and path.is_dir():
        path = path.resolve()  # a link to a folder: the film goes where it points, the link stays
    if path.exists() and not path.is_dir():
        raise SaveError(f"{path}: exists and is not a folder")
    if path.exists():
        _target_state(path)  # refused before a picture is drawn
    parent = path.resolve().parent
    target = path.resolve()
    stale = (".tmp", ".old")
    remove_stale_temporaries(target, stale, f".{path.name}.", _remove_own_folder)  # first: one left at most
    tmp = aside = None
    held = []
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent))
        held.append(hold(tmp))  # locked while written: not a stale temporary
        (tmp / PARTIAL).write_bytes(b"")
        n = 0
        for n, f in enumerate(_counted(frames, progress), 1):
            _write_bytes(tmp / FRAME_PATTERN.format(n), _png_bytes(f))
        if not n:
            raise AohmError("no picture to write")
        (tmp / MANIFEST).write_text(
            f"{RASTER_HEADER.line}\nfps {fmt_number(fps)}\nframes {n}\npattern {FRAME_PATTERN}\n"
        )
        state = _target_state(path) if path.exists() else "new"
        aside = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".old", dir=parent))
        held.append(hold(aside))
        if state == "shared":
            # only the old film's own files are swapped, by renames: nothing the program did not
            # write is copied, moved or removed (a mount point in the folder stays as it is)
            _swap_own_files(tmp, path, aside)
        else:
            os.unlink(tmp / PARTIAL)
            aside.rmdir()  # a free name beside the target
            if state == "new":
                give_usual_mode(tmp, path, directory=True)
                os.replace(tmp, path)
            else:  # the old film (only this program's files) is swapped out whole by two renames
                shutil.copymode(path, tmp)
                held.append(hold(path))  # the old folder, locked before it becomes the aside
                os.replace(path, aside)
                try:
                    os.replace(tmp, path)
                except BaseException:
                    os.replace(aside, path)
                    raise
            tmp = None
        _release(held)
        for left in (tmp, aside):  # the old film's files, the emptied temporary: file by file
            if left is not None:
                _remove_own_folder(left)
        tmp = aside = None
        remove_stale_temporaries(target, stale, f".{path.name}.", _remove_own_folder)  # what killed exports left
        return n
    except BaseException as e:
        for left in (tmp, aside):
            if left is not None and left.exists():
                _remove_own_folder(left)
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
    is accepted for the registry's sake (the pictures are read in one go).

    Local files only: pictures are read as bytes by this program's own
    reader (a regular file, within the byte budget) and decoded from memory; a video goes to
    ffmpeg as an absolute 'file:' path (aohm.io.video), so no path is ever taken for a URL."""
    p = Path(path)
    if not p.exists():
        raise FormatError(p, None, "no such file or folder")
    try:
        if p.is_dir():
            return _read_folder(p)
        suffix = p.suffix.lower()
        if suffix == ".png":
            return RasterFilm(_read_png(p)[None], 25.0, str(p))
        if suffix == ".gif":
            return _read_gif(p)
        if suffix == ".mp4":
            return _read_mp4(p)
    except (FormatError, AohmError):
        raise
    except Exception as e:
        raise FormatError(p, None, f"cannot read the pictures: {e}") from None
    raise FormatError(p, None, "not a raster film (expected a folder of PNGs, .png, .gif or .mp4)")


def _read_png(p: Path) -> np.ndarray:
    import imageio.v3 as iio  # deferred: heavy, see the note under the imports

    return _rgb(iio.imread(read_bytes(p), extension=".png"))


def _rgb(img) -> np.ndarray:
    img = np.asarray(img)
    if img.ndim == 2:
        img = np.repeat(img[..., None], 3, axis=-1)
    return np.ascontiguousarray(img[..., :3].astype(np.uint8))


def _read_folder(p: Path) -> RasterFilm:
    numbered = []
    for f in p.iterdir():
        m = _NUMBER.search(f.name)
        if m and not f.name.startswith("."):
            numbered.append((int(m.group(1)), f))
    if not numbered:
        raise FormatError(p, None, "the folder holds no numbered PNG pictures")
    numbered.sort()
    pics = [_read_png(f) for _, f in numbered]
    if len({x.shape for x in pics}) != 1:
        raise FormatError(p, None, "the pictures in the folder differ in size")
    fps = 25.0
    manifest = p / MANIFEST
    if manifest.is_file():
        for k, line in enumerate(read_text(manifest).splitlines(), 1):
            parts = line.split()
            if len(parts) == 2 and parts[0] == "fps":
                try:
                    fps = float(parts[1])
                except ValueError:
                    fps = float("nan")
                if not fps_ok(fps):  # the one range of every reader (io/bounds.py)
                    raise FormatError(
                        manifest, k, f"fps must be a positive number of frames per second, not {parts[1]!r}"
                    )
    return RasterFilm(np.stack(pics), fps, str(p))


def _read_gif(p: Path) -> RasterFilm:
    from PIL import Image, ImageSequence  # deferred: heavy, see the note under the imports

    with Image.open(io.BytesIO(read_bytes(p))) as im:
        pics, durations = [], []
        for fr in ImageSequence.Iterator(im):
            pics.append(np.asarray(fr.convert("RGB")))
            durations.append(fr.info.get("duration", 40) or 40)
    fps = 1000.0 * len(durations) / float(np.sum(durations))  # delays vary by 1/100 s (gif_delay)
    return RasterFilm(np.stack(pics), fps, str(p))


def _read_mp4(p: Path) -> RasterFilm:
    from aohm.io.video import read_video  # ffmpeg on local files only (io/video.py)

    if not p.is_file():
        raise FormatError(p, None, "not a regular file; only files on disk are read")
    pictures, (w, h), fps = read_video(p)
    pics = [np.frombuffer(b, np.uint8).reshape(h, w, 3) for b in pictures]
    if not pics:
        raise FormatError(p, None, "the video holds no frames")
    return RasterFilm(np.stack(pics), fps, str(p))
