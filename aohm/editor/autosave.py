"""Autosave and recovery: nothing an animator did is lost to a crash.

Every running editor owns one *recovery file* in the recovery folder (``$XDG_STATE_HOME/aohm/
recovery``, by default ``~/.local/state/aohm/recovery``): a native film written atomically
whenever the film has unsaved changes and a tick comes (the window ticks every N seconds), with
a comment line saying which film it recovers. Beside it a lock file is held open, locked, for
the editor's lifetime; after a crash or a kill -9 the system drops the lock, so the next editor
knows the recovery file is an orphan and offers it. A clean exit, and any tick that finds the
film saved, removes the recovery file.

Qt-free: the window's timer and dialogs are in :mod:`aohm.ui.autosave`.
"""

from __future__ import annotations

import json
import os
import sys
import time
import uuid
from dataclasses import dataclass
from pathlib import Path

from aohm.errors import AohmError, FormatError
from aohm.io.atomic import SaveError, remove_stale_temporaries
from aohm.io.film import load_film, save_film
from aohm.io.text import read_text
from aohm.model.film import Film

if sys.platform != "win32":
    import fcntl
else:  # Windows: a lock file's owner is told by its process id instead
    fcntl = None

#: The seconds between autosaves when the settings say nothing.
DEFAULT_INTERVAL_S = 60
_MARK = "aohm-recovery "


def recovery_folder() -> Path:
    base = os.environ.get("XDG_STATE_HOME") or Path.home() / ".local" / "state"
    return Path(base) / "aohm" / "recovery"


@dataclass(frozen=True)
class Recovery:
    """An orphaned recovery file: what it recovers and when it was written."""

    path: Path
    original: Path | None  # the film's own file, None for a film never saved
    name: str
    saved_at: float  # seconds since the epoch
    frames: int

    def describe(self) -> str:
        when = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(self.saved_at))
        where = str(self.original) if self.original else "a film never saved"
        return f"{self.name} ({where}), {self.frames} frame{'s' if self.frames != 1 else ''}, autosaved {when}"


class Autosaver:
    """The recovery file of one editing session."""

    def __init__(self, session, folder=None):
        self.session = session
        self.folder = Path(folder) if folder is not None else recovery_folder()
        self.id = f"{os.getpid()}-{uuid.uuid4().hex[:12]}"
        self.path = self.folder / f"{self.id}.film"
        self.lock_path = self.folder / f"{self.id}.lock"
        self._lock_fd: int | None = None
        self._written_revision: int | None = None
        self.last_error: str | None = None

    # --- the lock that says 'this editor is alive' ------------------------------------------
    def _hold_lock(self) -> None:
        if self._lock_fd is not None:
            return
        self.folder.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o600)
        if fcntl is not None:
            fcntl.flock(fd, fcntl.LOCK_EX)
        os.write(fd, str(os.getpid()).encode())
        self._lock_fd = fd

    def _drop_lock(self) -> None:
        if self._lock_fd is None:
            return
        try:
            os.unlink(self.lock_path)
        except OSError:
            pass
        os.close(self._lock_fd)
        self._lock_fd = None

    # --- ticks ---------------------------------------------------------------------------------
    def tick(self) -> bool:
        """Write the recovery file if the film has changes not yet in it; remove it once the
        film is saved. True if something was written. A failure is kept in ``last_error``
        (the next tick tries again) rather than raised into a timer."""
        s = self.session
        if not s.modified:
            self.remove()
            return False
        if self._written_revision == s.revision or s.gesture_open:
            return False  # a drag under way is saved when it ends (its inbetweens follow then)
        try:
            self._hold_lock()
            # absolute: the next editor may start in another folder
            meta = {
                "original": str(Path(s.path).resolve()) if s.path else None,
                "name": s.name,
                "saved": time.time(),
                "revision": s.revision,
            }
            save_film(s.film, self.path, comment=_MARK + json.dumps(meta, ensure_ascii=True))
        except (AohmError, OSError) as e:
            self.last_error = f"autosave failed: {e}"
            return False
        self.last_error = None
        self._written_revision = s.revision
        return True

    def remove(self) -> None:
        """The recovery file goes (the film is saved, or the editor closes cleanly)."""
        for p in (self.path,):
            try:
                os.unlink(p)
            except OSError:
                pass
        remove_stale_temporaries(self.path)
        self._written_revision = None

    def close(self) -> None:
        """A clean exit: nothing to recover."""
        self.remove()
        self._drop_lock()


def _alive(lock: Path) -> bool:
    """Is the editor that owns ``lock`` still running?"""
    try:
        fd = os.open(lock, os.O_RDWR)
    except OSError:
        return False
    try:
        if fcntl is not None:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                return True
            return False
        try:
            pid = int(os.read(fd, 32) or b"0")
        except ValueError:
            return False
    finally:
        os.close(fd)
    try:
        os.kill(pid, 0)
    except OSError:
        return False
    return True


def read_recovery(path) -> Recovery:
    """What a recovery file recovers (FormatError if it is not one)."""
    path = Path(path)

    head = read_text(path).split("\n", 40)[:40]  # read once, the header lines looked at
    for line in head[:3]:
        if line.startswith("# " + _MARK):
            try:
                meta = json.loads(line[len("# " + _MARK) :])
                original = Path(meta["original"]) if meta.get("original") else None
                return Recovery(path, original, str(meta.get("name") or path.name), float(meta["saved"]), _frames(head))
            except (ValueError, KeyError, TypeError):
                break
    raise FormatError(path, 2, "not a recovery file (no 'aohm-recovery' line)")


def _frames(lines: list[str]) -> int:
    for line in lines:
        w = line.split()
        if len(w) == 2 and w[0] == "frames" and w[1].isdigit():
            return int(w[1])
    return 0


def orphans(folder=None) -> list[Recovery]:
    """Recovery files no running editor owns, newest first (a crash left them)."""
    folder = Path(folder) if folder is not None else recovery_folder()
    out: list[Recovery] = []
    try:
        films = sorted(folder.glob("*.film"))
    except OSError:
        return out
    for lock in folder.glob("*.lock"):  # a killed editor whose film was saved leaves a bare lock
        if not lock.with_suffix(".film").exists() and not _alive(lock):
            try:
                os.unlink(lock)
            except OSError:
                pass
    for f in films:
        if _alive(f.with_suffix(".lock")):
            continue
        try:
            out.append(read_recovery(f))
        except (AohmError, OSError):
            continue
    return sorted(out, key=lambda r: r.saved_at, reverse=True)


def recover(recovery: Recovery) -> Film:
    """The film a recovery file holds."""
    return load_film(recovery.path)


def discard(recovery: Recovery) -> None:
    """Forget an orphan: the recovery file, its lock and what its killed saves left go."""
    for p in (recovery.path, recovery.path.with_suffix(".lock")):
        try:
            os.unlink(p)
        except OSError:
            pass
    remove_stale_temporaries(recovery.path)


__all__ = [
    "Autosaver",
    "DEFAULT_INTERVAL_S",
    "Recovery",
    "SaveError",
    "discard",
    "orphans",
    "read_recovery",
    "recover",
    "recovery_folder",
]
