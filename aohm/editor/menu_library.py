"""The menu commands the editor offers (DO-COM, CHANGE-PAR, DEFINE-COM, DEL-COM): the system
library and the animator's own file, read for the figure being edited, and the animator's
commands added or deleted together with their file — all or nothing, so the library in the
editor is always what the file holds."""

from __future__ import annotations

from pathlib import Path

from aohm.errors import AohmError
from aohm.motion.command import MenuCommand
from aohm.motion.library import Library, load_library


class UserFileNotWritten(AohmError):
    """The animator's command file could not be written; the library was put back as the file is."""


class MenuLibrary:
    """The library for the session's figure, read once per figure: another figure's joint
    names decide which commands apply, so a new figure reads it afresh."""

    def __init__(self, session, user_path=None):
        self.session = session
        self.user_path = user_path  # None: the animator's default file (aohm.motion.default_user_path)
        self.library: Library | None = None
        self._skeleton = None

    def current(self) -> tuple[Library, list]:
        """(the library, the errors of commands skipped) — errors only when it was just read."""
        sk = self.session.skeleton
        if self.library is not None and self._skeleton is sk:
            return self.library, []
        self._skeleton = sk
        self.library, errors = load_library(user_path=self.user_path, skeleton=sk)
        return self.library, list(errors or [])


def add_user_command(library: Library, command: MenuCommand) -> Path:
    """Add (or replace) the animator's ``command`` and write their file; the path written.

    Refused by the library, nothing changes; the file not written, the library is put back
    as the file has it (the command it replaced, or none) and the error says so."""
    replaced = library.get(command.name) if command.name in library else None
    library.add_user(command)
    try:
        return library.save_user()
    except (AohmError, OSError) as e:
        if replaced is not None:
            library.add_user(replaced)
        else:
            library.delete(command.name)
        raise UserFileNotWritten(f"menu command {command.name} not saved: {e}") from None


def delete_user_command(library: Library, name: str) -> MenuCommand:
    """Delete the animator's command ``name`` and write their file; the command deleted.
    The file not written, the library keeps it (as the file does) and the error says so."""
    command = library.get(name)
    library.delete(name)
    try:
        library.save_user()
    except (AohmError, OSError) as e:
        library.add_user(command)
        raise UserFileNotWritten(f"menu command {name} not deleted: {e}") from None
    return command
