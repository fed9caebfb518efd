"""Menu commands within budgets: a 'call bomb' and deep chains are
refused when loaded, an overflowing translation or rotation is refused with the joint and the
value, and the film written stays one `aohm info` reads."""

from __future__ import annotations

import numpy as np
import pytest

from aohm import DATA_DIR
from aohm.cli import main
from aohm import policy
from aohm.io.film import load_film
from aohm.model.pose import Pose
from aohm.motion.command import MAX_CALL_DEPTH, MenuCommand, apply_command
from aohm.motion.library import CommandRefused, Library, expansion, load_library
from aohm.motion.operations import Call, Rotation, Translation


@pytest.fixture(autouse=True)
def no_user_file(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))


def _bomb(levels: int) -> str:
    """Each level calls the one below twice: level k runs 2^k rotations (1.3 KB for 30 levels)."""
    out = ["AOHM-MENU-COMMANDS 1", "command L0", "  rotate RKNEE theta by 0", "end"]
    for i in range(1, levels + 1):
        out += [f"command L{i}", f"  call L{i - 1}", f"  call L{i - 1}", "end"]
    return "\n".join(out) + "\n"


def _chain(n: int) -> str:
    out = ["AOHM-MENU-COMMANDS 1", "command C0", "  rotate RKNEE theta by 0", "end"]
    for i in range(1, n):
        out += [f"command C{i}", f"  call C{i - 1}", "end"]
    return "\n".join(out) + "\n"


def test_a_call_bomb_is_refused_at_load_and_apply_ends(tmp_path, capsys):
    f = tmp_path / "bomb.file"
    f.write_text(_bomb(30))
    lib, errors = load_library(user_path=f)
    biggest = max(k for k in range(31) if 2**k <= policy.MAX_MENU_OPERATIONS)
    assert f"L{biggest}" in lib and f"L{biggest + 1}" not in lib
    refused = {e.message.split()[1] for e in errors}
    assert refused == {f"L{k}" for k in range(biggest + 1, 31)}
    assert all(f"more than {policy.MAX_MENU_OPERATIONS} primitive operations" in e.message for e in errors)
    out = tmp_path / "o.film"
    code = main(["apply", str(DATA_DIR / "joint.file"), "--user-commands", str(f), "--command", "L30", "-o", str(out)])
    assert code == 2 and not out.exists() and "L30" in capsys.readouterr().err


def test_3000_chained_commands_load_up_to_the_call_depth(tmp_path):
    f = tmp_path / "chain.file"
    f.write_text(_chain(3000))
    lib, errors = load_library(user_path=f)
    assert f"C{MAX_CALL_DEPTH - 1}" in lib and f"C{MAX_CALL_DEPTH}" not in lib
    assert len(errors) == 3000 - MAX_CALL_DEPTH
    assert all(f"more than {MAX_CALL_DEPTH} deep" in e.message for e in errors)


def test_a_3000_command_ring_is_each_reported_once(tmp_path):
    n = 3000
    text = "AOHM-MENU-COMMANDS 1\n" + "".join(f"command R{i}\n call R{(i + 1) % n}\nend\n" for i in range(n))
    f = tmp_path / "ring.file"
    f.write_text(text)
    lib, errors = load_library(user_path=f)
    assert not any(f"R{i}" in lib for i in range(n))
    assert sorted(e.line for e in errors) == [2 + 3 * i for i in range(n)]
    assert all("calls itself through" in e.message and len(e.message) < 600 for e in errors)


def test_expansion_counts_against_an_independent_count():
    lib, _ = load_library(user_path=False)
    counts = expansion(dict(lib._commands))

    def run(name):  # the plain recursive count
        return sum(run(op.command) if isinstance(op, Call) else 1 for op in lib.get(name).operations)

    for name in lib.names():
        assert counts[name][0] == run(name)


def test_add_user_and_a_hand_built_library_refuse_a_bomb(skeleton):
    cmds = [MenuCommand("B0", False, [Rotation("RKNEE", 1, 0.0)])]
    cmds += [MenuCommand(f"B{i}", False, [Call(f"B{i - 1}"), Call(f"B{i - 1}")]) for i in range(1, 25)]
    lib = Library(cmds[:-1])  # unchecked: built by hand
    with pytest.raises(CommandRefused, match="primitive operations"):
        lib.add_user(cmds[-1])
    result = apply_command(skeleton, Pose.initial(skeleton), cmds[-2], lib)
    assert not result.ok and "primitive operations" in result.refused[0]


def test_translating_by_1e308_twice_is_refused_and_the_film_reads_back(tmp_path, capsys):
    f = tmp_path / "far.file"
    f.write_text("AOHM-MENU-COMMANDS 1\ncommand FAR\n translate by 1e308 0 0\n translate by 1e308 0 0\nend\n")
    out = tmp_path / "far.film"
    code = main(["apply", str(DATA_DIR / "joint.file"), "--user-commands", str(f), "--command", "FAR", "-o", str(out)])
    err = capsys.readouterr().err
    assert "body (root)" in err and "1e+308" in err
    if code == 0:  # the first step was done, the overflowing second refused
        film = load_film(out)
        assert np.isfinite(film.roots).all()
        assert main(["info", str(out)]) == 0


def test_an_overflowing_rotation_names_the_joint(skeleton):
    sk = skeleton
    free = next(sk.names[j] for j in range(len(sk)) if sk.free[j, 2] and sk.limits[j].psi is None)
    cmd = MenuCommand("SPIN", False, [Rotation(free, 3, 1.7e308), Rotation(free, 3, 1.7e308)])
    result = apply_command(sk, Pose.initial(sk), cmd)
    assert result.refused and free in result.refused[0] and f"±{policy.MAX_ANGLE:g}°" in result.refused[0]
    assert np.isfinite(result.pose.angles).all()


def test_translation_beyond_the_coordinate_limit_is_refused(skeleton):
    cmd = MenuCommand("AWAY", False, [Translation(2 * policy.MAX_COORDINATE, 0.0, 0.0, relative=False)])
    result = apply_command(skeleton, Pose.initial(skeleton), cmd)
    assert not result.ok and result.pose == Pose.initial(skeleton)
