"""Noticing that another program changed the film's file while it was open.

A stamp (inode, size, modification time in ns) is taken whenever the editor reads or writes
the file; before the editor overwrites it, the stamp is compared with the file on disk. A save
by another program that replaces the file (a new inode) or rewrites it (size or time) is
noticed, so the animator can choose instead of silently overwriting it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class DiskStamp:
    inode: int
    size: int
    mtime_ns: int

    @classmethod
    def of(cls, path) -> "DiskStamp | None":
        """The file's stamp now, or None if there is no file."""
        try:
            st = os.stat(path)
        except OSError:
            return None
        return cls(st.st_ino, st.st_size, st.st_mtime_ns)


class DiskWatch:
    """The stamp of the file a session is edited from, and whether it changed since."""

    def __init__(self):
        self.path: Path | None = None
        self.stamp: DiskStamp | None = None

    def taken(self, path) -> None:
        """The editor has just read or written ``path`` (None: the film has no file)."""
        self.path = Path(path) if path is not None else None
        self.stamp = DiskStamp.of(self.path) if self.path is not None else None

    def changed_behind(self, target) -> bool:
        """Would saving to ``target`` overwrite changes another program made since we read or
        wrote it? False for a file we never read (save as onto another file asks elsewhere)."""
        if self.path is None or Path(target).resolve() != self.path.resolve():
            return False
        now = DiskStamp.of(self.path)
        return now != self.stamp and not (now is None and self.stamp is None)
