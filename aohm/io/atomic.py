"""Atomic saving: a failed save leaves the old file exactly as it was, and a save killed half way
leaves only its temporary, which the next save of the same target removes before it writes its
own (so at most one is ever left per target). Only what this program could have written is
removed: regular files of its temporary names, never a folder or a symlink of such a name."""

from __future__ import annotations

import hashlib
import os
import re
import stat
import sys
import tempfile
from pathlib import Path

if sys.platform != "win32":
    import fcntl
else:  # Windows: no advisory locks; stale temporaries are still told by name
    fcntl = None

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


#: What mkstemp puts between prefix and suffix (8 characters of [a-z0-9_]).
_RANDOM = re.compile(r"[a-z0-9_]{8}")
_SUFFIX = ".tmp"


def _name_max(folder) -> int:
    try:
        return int(os.pathconf(folder, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        return 255


def temp_prefix(path) -> str:
    """The start of every temporary name of ``path``: '.NAME.' when '.NAME.XXXXXXXX.tmp' fits the
    folder's name limit, else a shortened name with a digest of the whole one, so a legal
    250-character target can still be saved and its temporaries still be told apart."""
    path = Path(path)
    name = path.name
    folder = path.parent if str(path.parent) else Path(".")
    room = _name_max(folder) - 2 - 8 - len(_SUFFIX)  # the dots, mkstemp's 8, '.tmp'
    if len(name.encode("utf-8", "surrogateescape")) <= room:
        return f".{name}."
    digest = hashlib.sha1(name.encode("utf-8", "surrogateescape")).hexdigest()[:8]
    keep = name
    while len(keep.encode("utf-8", "surrogateescape")) > room - 9:
        keep = keep[:-1]
    return f".{keep}~{digest}."


def lock(fd, blocking: bool = True) -> bool:
    """An exclusive advisory lock: a save holds one on its temporary while it writes, so a
    concurrent save of the same target never takes it for a stale one."""
    if fcntl is None:
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | (0 if blocking else fcntl.LOCK_NB))
        return True
    except OSError:
        return False


def stale_temporaries(path, suffixes=(_SUFFIX,), prefix: str | None = None, folders: bool = False) -> list[Path]:
    """Temporaries of ``path`` that no running save holds (left by a killed or crashed save):
    regular files (with ``folders``, folders too: a raster film's), named ``prefix`` + mkstemp's
    8 characters + one of ``suffixes``, that this program could have made: not a symlink, owned
    by this user, with one link (a hard link would make a user's file look like one). A save
    holds a lock on its temporary while it works."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    prefix = temp_prefix(path) if prefix is None else prefix
    out: list[Path] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return out
    uid = os.getuid() if hasattr(os, "getuid") else None
    for entry in entries:
        n = entry.name
        suffix = next((x for x in suffixes if n.endswith(x)), None)
        if suffix is None or not (n.startswith(prefix) and _RANDOM.fullmatch(n[len(prefix) : len(n) - len(suffix)])):
            continue
        try:
            if entry.is_symlink():
                continue
            st = entry.stat(follow_symlinks=False)
            kind_ok = (stat.S_ISREG(st.st_mode) and st.st_nlink == 1) or (folders and stat.S_ISDIR(st.st_mode))
            if not kind_ok or (uid is not None and st.st_uid != uid):
                continue
            fd = os.open(entry.path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0))
        except OSError:
            continue
        try:
            if lock(fd, blocking=False) and os.fstat(fd).st_ino == st.st_ino == os.stat(entry.path).st_ino:
                out.append(Path(entry.path))
        except OSError:
            pass
        finally:
            os.close(fd)
    return out


def remove_stale_temporaries(path, suffixes=(_SUFFIX,), prefix: str | None = None, remove_folder=None) -> int:
    """Remove what killed saves of ``path`` left behind; returns how many were removed.

    Only regular files are unlinked here (a folder of a temporary's name was once removed with
    everything in it). A folder temporary (a raster film's) goes only through
    ``remove_folder(folder) -> bool``, which removes the files its writer put there and nothing
    else; without one, folders are left alone."""
    removed = 0
    for tmp in stale_temporaries(path, suffixes, prefix, folders=remove_folder is not None):
        try:
            st = os.lstat(tmp)
            if stat.S_ISDIR(st.st_mode):
                removed += bool(remove_folder(tmp))
            elif stat.S_ISREG(st.st_mode):
                os.unlink(tmp)
                removed += 1
        except OSError:
            pass
    return removed


def hold(path) -> int:
    """An open, locked descriptor on ``path`` (a temporary file or folder being written): close
    it when the save is over. Nobody takes the temporary for a stale one meanwhile."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:  # a folder cannot be opened here (Windows): no lock, nothing else lost
        return -1
    lock(fd)
    return fd


def write_atomic(path, data: str | bytes) -> None:
    """Write to a temporary file in the same folder, fsync it, then ``os.replace`` the target.

    After a successful save, the temporaries earlier saves of this target left behind (a kill
    -9 in the middle) are removed; ones a running save still holds are left alone.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    raw = data.encode("utf-8") if isinstance(data, str) else data
    prefix = temp_prefix(path)
    remove_stale_temporaries(path)  # first: after a kill, at most this save's temporary is left
    for _attempt in range(3):
        try:
            fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=_SUFFIX, dir=folder)
        except OSError as e:
            raise SaveError(f"{path}: cannot write here: {e.strerror or e}") from None
        lock(fd)
        try:  # a cleaner may have taken it between mkstemp and the lock: then take another
            same = os.fstat(fd).st_ino == os.stat(tmp).st_ino
        except OSError:
            same = False
        if same:
            break
        os.close(fd)
    else:
        raise SaveError(f"{path}: cannot write here: the temporary file keeps disappearing")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
            give_usual_mode(tmp, path)
            os.replace(tmp, path)  # still locked: the lock goes with the file's last close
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
    remove_stale_temporaries(path)
