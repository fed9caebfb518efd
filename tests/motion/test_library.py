"""The menu-command library and its m-com files: broken commands reported and skipped."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.errors import FormatError
from aohm.motion.command import MenuCommand, UnknownCommand
from aohm.io.mcom import mcom_text, parse_mcom
from aohm.motion.library import CommandRefused, SYSTEM_FILE, command_of, default_user_path, load_library
from aohm.motion.operations import Call, Positioning, Rotation, Translation

BROKEN = """AOHM-MENU-COMMANDS 1
command GOOD
    rotate RKNEE theta by 10
end
command BADJOINT
    rotate RKNEEE theta by 10
end
command BADOP
    twist RKNEE 10
end
command SELF
    rotate RKNEE theta by 1
    call SELF
end
command LOOPA
    call LOOPB
end
command LOOPB
    call LOOPA
end
command MISSING
    translate by 1 2
end
command NOAXIS
    rotate RKNEE by 10
end
command CALLSBROKEN
    call BADJOINT
end
command CALLSGOOD
    call GOOD
    position RWRIST to -18 120 30
end
command NOEND
    rotate LKNEE theta to 5
"""


def _load(tmp_path, text, user=None):
    f = tmp_path / "m-com.file"
    f.write_text(text)
    u = None
    if user is not None:
        u = tmp_path / "user-m-com.file"
        u.write_text(user)
    return load_library(f, u or False)


def test_the_system_library_loads_with_at_least_15_commands():
    lib, errors = load_library(user_path=False)
    assert errors == []
    assert len(lib.system_names()) >= 15
    for name in (
        "STEP-RIGHT",
        "STEP-LEFT",
        "SIT",
        "KNEEL",
        "BOW",
        "CROUCH",
        "JUMP-TAKEOFF",
        "RAISE-ARMS",
        "WAVE-RIGHT",
        "POINT-FORWARD",
        "REACH-FORWARD",
        "T-POSE",
        "HANDS-ON-HIPS",
        "TURN-LEFT",
        "TURN-RIGHT",
    ):
        assert lib.get(name).system


def test_each_broken_command_is_one_error_with_file_and_line_and_the_rest_loads(tmp_path):
    lib, errors = _load(tmp_path, BROKEN)
    assert sorted(lib.names()) == ["CALLSGOOD", "GOOD"]
    by_line = {e.line: e for e in errors}
    assert all(isinstance(e, FormatError) and e.path.endswith("m-com.file") for e in errors)
    assert "RKNEEE" in by_line[6].message  # unknown joint, at its line
    assert "twist" in by_line[9].message  # unknown operation
    assert "SELF" in by_line[11].message and "itself" in by_line[11].message
    assert "LOOPA" in by_line[15].message and "LOOPB" in by_line[15].message  # through another
    assert 18 in by_line  # the other half of the cycle
    assert "3 numbers" in by_line[22].message  # missing values
    assert "axis" in by_line[25].message
    assert "BADJOINT" in by_line[28].message  # calls a broken command
    assert "end" in by_line[34].message  # no end
    assert len(errors) == 9


def test_a_file_without_the_header_is_one_error(tmp_path):
    lib, errors = _load(tmp_path, "command X\n rotate RKNEE theta by 1\nend\n")
    assert len(lib) == 0 and len(errors) == 1 and errors[0].line == 1


def test_system_commands_cannot_be_deleted_or_overwritten(tmp_path):
    lib, _ = load_library(user_path=tmp_path / "u.file")
    with pytest.raises(CommandRefused, match="system command"):
        lib.delete("STEP-RIGHT")
    with pytest.raises(CommandRefused, match="system command"):
        lib.add_user(MenuCommand("SIT", False, [Rotation("RKNEE", 1, 1.0)]))
    assert lib.get("SIT").system


def test_unknown_names_are_typed_errors(tmp_path):
    lib, _ = load_library(user_path=tmp_path / "u.file")
    with pytest.raises(UnknownCommand, match="NOPE"):
        lib.get("NOPE")
    with pytest.raises(UnknownCommand):
        lib.delete("NOPE")
    assert lib.get("step-right").name == "STEP-RIGHT"  # names are case-insensitive


def test_user_commands_are_saved_apart_and_load_back_exactly(tmp_path):
    upath = tmp_path / "cfg" / "user-m-com.file"
    lib, _ = load_library(user_path=upath)
    mine = MenuCommand(
        "MY-STEP",
        False,
        [
            Call("STEP-RIGHT"),
            Translation(0.1, 0.0, 1 / 3),
            Rotation("RKNEE", 1, 12.345678901234567, relative=False),
            Positioning("RWRIST.end", 0.0, 5.0, 0.0, relative=True),
        ],
    )
    lib.add_user(mine)
    lib.save_user()
    assert upath.exists() and SYSTEM_FILE.read_text().count("MY-STEP") == 0
    again, errors = load_library(user_path=upath)
    assert errors == []
    got = again.get("MY-STEP")
    assert not got.system and got.operations == mine.operations  # bit-exact numbers
    again.delete("MY-STEP")
    assert "MY-STEP" not in again


def test_add_user_refuses_cycles_and_unknown_calls(tmp_path):
    lib, _ = load_library(user_path=tmp_path / "u.file")
    lib.add_user(MenuCommand("A", False, [Rotation("RKNEE", 1, 1.0)]))
    lib.add_user(MenuCommand("B", False, [Call("A")]))
    with pytest.raises(CommandRefused, match="itself"):
        lib.add_user(MenuCommand("A", False, [Call("B")]))
    with pytest.raises(CommandRefused, match="not in the library"):
        lib.add_user(MenuCommand("C", False, [Call("ZZZ")]))
    with pytest.raises(CommandRefused, match="called by"):
        lib.delete("A")


def test_user_file_cannot_replace_a_system_command(tmp_path):
    user = "AOHM-MENU-COMMANDS 1\ncommand SIT\n    rotate RKNEE theta by 1\nend\n"
    f = tmp_path / "user-m-com.file"
    f.write_text(user)
    lib, errors = load_library(user_path=f)
    assert lib.get("SIT").system
    assert len(errors) == 1 and errors[0].line == 2 and "system" in errors[0].message


def test_default_user_file_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    assert default_user_path() == tmp_path / "aohm" / "user-m-com.file"


def test_text_round_trip_of_the_system_file():
    texts, errors = parse_mcom(SYSTEM_FILE.read_text(), SYSTEM_FILE)
    cmds = [command_of(t, True) for t in texts]
    again_texts, errors2 = parse_mcom(mcom_text(cmds), "x")
    again = [command_of(t, True) for t in again_texts]
    assert errors == errors2 == []
    assert [c.operations for c in cmds] == [c.operations for c in again]


_finite = st.floats(-1e6, 1e6, allow_nan=False)
_op = st.one_of(
    st.builds(Rotation, st.sampled_from(["RKNEE", "WAIST", "LSHOULDER"]), st.integers(1, 3), _finite, st.booleans()),
    st.builds(Translation, _finite, _finite, _finite, st.booleans()),
    st.builds(Positioning, st.sampled_from(["RWRIST", "LANKLE.end"]), _finite, _finite, _finite, st.booleans()),
    st.builds(Call, st.sampled_from(["STEP-RIGHT", "SIT"])),
)


@settings(max_examples=40, deadline=None)
@given(commands=st.lists(st.lists(_op, min_size=1, max_size=6), min_size=1, max_size=4))
def test_any_commands_written_read_back_identically(skeleton, commands):
    made = [MenuCommand(f"C{i}", False, ops) for i, ops in enumerate(commands)]
    text = mcom_text(made)
    texts, errors = parse_mcom(text, "u.file", joints=skeleton.names, points=skeleton.effector_names)
    back = [command_of(t, False) for t in texts]
    assert errors == []
    assert [c.name for c in back] == [c.name for c in made]
    assert [c.operations for c in back] == [c.operations for c in made]


def test_a_named_user_file_that_does_not_exist_is_reported(tmp_path):
    lib, errors = load_library(user_path=tmp_path / "missing.file")
    assert len(errors) == 1 and "no such file" in errors[0].message and errors[0].line is None
    assert lib.user_path == tmp_path / "missing.file"  # new commands still go there


def test_a_user_file_whose_folder_cannot_be_made_is_a_save_error(tmp_path):
    from aohm.io.atomic import SaveError

    blocker = tmp_path / "plain-file"
    blocker.write_text("")
    lib, _ = load_library(user_path=False)
    with pytest.raises(SaveError):
        lib.save_user(blocker / "sub" / "u.file")


DESCRIBED = """AOHM-MENU-COMMANDS 1
# a file's own comment, not a command's

# Bend the right knee
# a little.
command BEND
    rotate RKNEE theta by 10
end
command PLAIN
    rotate RKNEE theta by 5
    rotate RHIP phi by 5
    translate by 0 -2 0
    call BEND
end
command INLINE   # the hip only
    rotate RHIP theta by 3
end
"""


def test_a_commands_description_is_the_comment_above_it_and_survives_a_save():
    """DO-COM's list did not say what a command does; the file's comments say it."""
    commands, errors = parse_mcom(DESCRIBED)
    assert not errors
    described = {c.name: c.description for c in commands}
    assert described == {"BEND": "Bend the right knee a little.", "PLAIN": "", "INLINE": "the hip only"}
    again, errors = parse_mcom(mcom_text(commands))
    assert not errors and [(c.name, c.description, c.operations) for c in again] == [
        (c.name, c.description, c.operations) for c in commands
    ]
    plain = command_of(commands[1], system=False)
    assert plain.summary() == "rotates RKNEE, RHIP; moves the body; runs BEND"  # none written: what it does
    assert command_of(commands[0], system=True).copy().summary() == "Bend the right knee a little."


def test_every_system_command_says_what_it_does():
    library, errors = load_library()
    assert not errors
    for name in library.names():
        text = library.get(name).description
        assert len(text) > 15 and not text.startswith(("AOHM", "Format")), name
