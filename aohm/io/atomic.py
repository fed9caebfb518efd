"""Atomic saving: a failed save leaves the old file exactly as it was."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from aohm.errors import AohmError


class SaveError(AohmError):
    """The file could not be written (unwritable folder, full disk, ...)."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def give_usual_mode(tmp, path, directory: bool = False) -> None:
    """Give a temporary file (or folder) the mode the target would have had if written plainly.

    ``mkstemp``/``mkdtemp`` create private 0600/0700 entries; a saved film or picture should keep
    the old file's mode, or get the usual one the umask allows (0644 files, 0755 folders).
    """
    try:
        mode = os.stat(path).st_mode & 0o7777
    except OSError:
        mode = (0o777 if directory else 0o666) & ~_umask()
    os.chmod(tmp, mode)


def write_atomic(path, data: str | bytes) -> None:
    """Write to a temporary file in the same folder, fsync it, then ``os.replace`` the target."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    raw = data.encode("utf-8") if isinstance(data, str) else data
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    except OSError as e:
        raise SaveError(f"{path}: cannot write here: {e.strerror or e}") from None
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        give_usual_mode(tmp, path)
        os.replace(tmp, path)
    except BaseException as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(e, OSError):
            raise SaveError(f"{path}: cannot write: {e.strerror or e}") from None
        raise
    try:  # make the rename itself durable
        dfd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass
