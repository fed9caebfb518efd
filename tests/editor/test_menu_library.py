"""The editor's menu library: read once per figure, and the animator's commands added or
deleted together with their file (all or nothing)."""

from __future__ import annotations

import pytest

from aohm.editor import commands as C
from aohm.editor.menu_library import MenuLibrary, UserFileNotWritten, add_user_command, delete_user_command
from aohm.editor.session import Session
from aohm.io.atomic import SaveError
from aohm.model.film import Film
from aohm.motion.command import MenuCommand
from aohm.motion.library import load_library
from aohm.motion.operations import Rotation, Translation


@pytest.fixture
def library(tmp_path):
    lib, _ = load_library(user_path=tmp_path / "user.file")
    return lib


def failing(*a, **k):
    raise SaveError("disk full")


def test_read_once_per_figure(skeleton, arm_skeleton, monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    session = Session(Film.single(skeleton))
    menus = MenuLibrary(session)
    lib, errors = menus.current()
    assert "STEP-RIGHT" in lib and errors == []
    assert menus.current()[0] is lib
    C.History().push(C.ReplaceFilm(session, Film.single(arm_skeleton), "another figure"))
    other, _ = menus.current()
    assert other is not lib
    assert menus.current()[0] is other


def test_a_broken_user_file_is_said_once(skeleton, monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    (tmp_path / "aohm").mkdir()
    (tmp_path / "aohm" / "user-m-com.file").write_text("this is not a menu command file\n")
    menus = MenuLibrary(Session(Film.single(skeleton)))
    _, errors = menus.current()
    assert errors
    assert menus.current()[1] == []


def test_add_and_delete_reach_the_file(library):
    cmd = MenuCommand("MINE", False, [Translation(0.0, 1.0, 0.0)])
    path = add_user_command(library, cmd)
    assert load_library(user_path=path)[0].get("MINE").operations == cmd.operations
    gone = delete_user_command(library, "MINE")
    assert gone.operations == cmd.operations and "MINE" not in library
    assert "MINE" not in load_library(user_path=path)[0]


def test_a_failed_save_puts_the_library_back(library, monkeypatch):
    old = MenuCommand("MINE", False, [Translation(0.0, 1.0, 0.0)])
    add_user_command(library, old)
    monkeypatch.setattr(library, "save_user", failing)
    with pytest.raises(UserFileNotWritten, match="MINE not saved: disk full"):
        add_user_command(library, MenuCommand("MINE", False, [Rotation("RELBOW", 1, 5.0)]))
    assert library.get("MINE").operations == old.operations
    with pytest.raises(UserFileNotWritten, match="NEW not saved"):
        add_user_command(library, MenuCommand("NEW", False, [Rotation("RELBOW", 1, 5.0)]))
    assert "NEW" not in library
    with pytest.raises(UserFileNotWritten, match="MINE not deleted: disk full"):
        delete_user_command(library, "MINE")
    assert library.get("MINE").operations == old.operations
