"""Grounded keys: ``support J ...`` in menu commands, the system commands standing on
the floor, and ``aohm check`` judging keys against the real floor.

The five films of the issue's table (built as the animator builds them: ``aohm apply --append``
from the initial orientation, then ``aohm interpolate``) had their last key 43–52.5 cm under the
floor and ``aohm check`` called them clean; here each is measured from its world positions."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from aohm.cli import main
from aohm.errors import FormatError
from aohm.interp.check import check_film, summary
from aohm.io.film import load_film
from aohm.io.mcom import parse_mcom
from aohm.kinematics.fk import forward, forward_pose, named_positions
from aohm.kinematics.support import floor_supports, on_supports, support_indices
from aohm.model.film import Film
from aohm.model.pose import Pose, random_in_limit_states
from aohm.motion.command import MenuCommand, apply_command, apply_operation
from aohm.motion.library import load_library
from aohm.motion.operations import Rotation, Support, Translation

LIB, _ = load_library(user_path=False)

TABLE = [
    ("KNEEL", "STAND"),
    ("SIT", "STAND"),
    ("CROUCH", "STAND"),
    ("SIT", "SIT"),
    ("CROUCH", "JUMP-TAKEOFF", "CROUCH"),
]


def _lowest(film: Film) -> np.ndarray:
    """(F,) the lowest joint or end-effector of every frame, from the world positions."""
    posed = forward(film.skeleton, film.roots, film.angles)
    return np.minimum(posed.positions[..., 1].min(axis=1), posed.effectors[..., 1].min(axis=1))


@pytest.mark.parametrize("chain", TABLE, ids=" → ".join)
def test_the_issues_films_stand_on_the_floor_and_check_clean(tmp_path, data_dir, capsys, chain):
    film = tmp_path / "chain.film"
    src = str(data_dir / "joint.file")
    for name in chain:
        assert main(["apply", src, "--command", name, "--append", "-o", str(film)]) == 0
        src = str(film)
    assert main(["interpolate", str(film), "--inbetweens", "10", "-o", str(film)]) == 0
    out = load_film(film)
    low = _lowest(out)
    keys = np.flatnonzero(out.keys)
    assert len(keys) == len(chain) + 1
    assert np.abs(low[keys]).max() <= 0.5  # every key on the floor, none under it
    assert low.min() >= -0.5  # and no inbetween under it
    capsys.readouterr()
    main(["check", str(film), "--json"])
    d = json.loads(capsys.readouterr().out)
    kinds = [f["kind"] for part in d["gaps"] + d["keys"] for f in part["flags"]]
    if chain == ("SIT", "SIT"):
        # the figure sits on nothing (no seat in the scene): held, it is out of balance, and
        # check says so — nothing else
        assert set(kinds) == {"balance"} and [k["key"] for k in d["keys"]] == [2, 3]
    else:
        assert kinds == [], d


def test_a_key_under_the_floor_is_flagged_by_check(skeleton, tmp_path, capsys):
    """An animator's own command with a fixed offset keeps working as written — and check says
    where it put the body: the key is named, with its depth, and the inbetweens beside it are
    judged against the real floor, not the key's own depth."""
    drop = MenuCommand("DROP", False, [Translation(0.0, -43.0, 0.0)])
    p0 = Pose.initial(skeleton)
    p1 = apply_command(skeleton, p0, drop, LIB).pose
    assert p1.root[1] == pytest.approx(p0.root[1] - 43.0)  # as written
    film = Film(skeleton, np.stack([p0.root, p1.root]), np.stack([p0.angles, p1.angles]))
    from aohm.interp import inbetween

    out, _ = inbetween(film, 10, stage2=False)
    report = check_film(out)
    assert not report.clean
    [key] = report.keys
    assert (key.key, key.number) == (12, 2)
    assert key.flags[0].kind == "under" and key.flags[0].value == pytest.approx(43.0)
    assert "key 2 (frame 12): the feet are 43 cm under the floor" in summary(report)
    assert report.counts()["under"] == 1 and report.counts()["floor"] == 1
    path = tmp_path / "drop.film"
    from aohm.io.film import save_film

    save_film(out, path)
    assert main(["check", str(path), "--json"]) == 1
    d = json.loads(capsys.readouterr().out)
    assert d["keys"][0]["frame"] == 12 and d["keys"][0]["flags"][0]["kind"] == "under"
    assert main(["check", str(path), "--no-floor"]) == 0  # no floor, nothing under it


# --- the system commands ---------------------------------------------------------------------


def _at(skeleton, pose):
    return named_positions(skeleton, forward_pose(skeleton, pose))


def test_kneel_keeps_the_left_foot_where_it_stood_and_puts_the_knee_down(skeleton):
    p0 = Pose.initial(skeleton)
    before = _at(skeleton, p0)
    after = _at(skeleton, apply_command(skeleton, p0, LIB.get("KNEEL"), LIB).pose)
    assert np.allclose(after["LANKLE.end"], before["LANKLE.end"], atol=1e-9)  # the left foot stays
    assert after["RKNEE"][1] < 8  # the knee is down
    assert min(v[1] for v in after.values()) == pytest.approx(0.0, abs=1e-9)


def test_sit_twice_is_sit_once(skeleton):
    once = apply_command(skeleton, Pose.initial(skeleton), LIB.get("SIT"), LIB).pose
    twice = apply_command(skeleton, once, LIB.get("SIT"), LIB).pose
    np.testing.assert_allclose(twice.root, once.root, atol=1e-9)


def test_stand_after_crouch_stands_on_the_same_feet(skeleton):
    p0 = Pose.initial(skeleton)
    crouch = apply_command(skeleton, p0, LIB.get("CROUCH"), LIB).pose
    stand = apply_command(skeleton, crouch, LIB.get("STAND"), LIB).pose
    np.testing.assert_allclose(stand.root, p0.root, atol=1e-9)


def test_the_system_commands_use_support_not_fixed_offsets():
    kinds = {op.kind for n in LIB.system_names() for op in LIB.get(n).operations}
    assert "translate" not in kinds and "support" in kinds
    assert LIB.get("KNEEL").operations[-1] == Support(("RKNEE", "LANKLE"))


# --- the statement ---------------------------------------------------------------------------


def test_support_reads_and_writes_and_an_unknown_joint_is_file_and_line(skeleton):
    text = (
        "AOHM-MENU-COMMANDS 1\n"
        "command GOOD\n    rotate LKNEE theta to 30\n    support LANKLE RANKLE.end\nend\n"
        "command BAD\n    rotate LKNEE theta to 30\n    support LANKLE TAIL\nend\n"
        "command EMPTY\n    support\nend\n"
    )
    cmds, errors = parse_mcom(text, "u.file", joints=skeleton.names, points=skeleton.effector_names)
    assert [c.name for c in cmds] == ["GOOD"]
    assert cmds[0].operations[1].joints == ("LANKLE", "RANKLE.end")
    assert [(e.line, isinstance(e, FormatError)) for e in errors] == [(8, True), (11, True)]
    assert "TAIL" in str(errors[0]) and "u.file:8" in str(errors[0])
    from aohm.io.mcom import mcom_text

    assert "    support LANKLE RANKLE.end\n" in mcom_text(cmds)


def test_a_support_on_a_joint_the_figure_lacks_is_refused_and_the_rest_runs(skeleton):
    cmd = MenuCommand("X", False, [Rotation("LKNEE", 1, 30.0, relative=False), Support(("TAIL",))])
    r = apply_command(skeleton, Pose.initial(skeleton), cmd, LIB)
    assert len(r.refused) == 1 and "TAIL" in r.refused[0] and "not placed" in r.refused[0]
    assert r.pose.angles[skeleton.joint_index("LKNEE"), 0] == 30.0


def test_a_support_has_no_parameters_to_change():
    from aohm.motion.operations import ParameterError

    with pytest.raises(ParameterError):
        Support(("LANKLE",)).with_parameters([1.0])
    with pytest.raises(ParameterError):
        Support(())


# --- the placement, against an independent computation --------------------------------------


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**31))
def test_placing_on_supports_puts_the_lowest_on_the_floor_and_keeps_those_that_stood(skeleton, seed):
    """Random legs: after placing, nothing named (nor anything else) is under the floor, the
    lowest named point or the body's lowest is on it, and each foot that was on the floor before
    and is on it after has moved horizontally by the same amount as the other (their mean is kept)."""
    rng = np.random.default_rng(seed)
    before = Pose.initial(skeleton)
    after = before.copy()
    legs = [skeleton.joint_index(n) for n in ("LHIP", "LKNEE", "LANKLE", "RHIP", "RKNEE", "RANKLE")]
    states = random_in_limit_states(skeleton, 1, rng, spread=25.0)[0]
    after.angles[legs] = states[legs]
    names = ("LANKLE", "RANKLE")
    placed = on_supports(skeleton, before, after, names)
    np.testing.assert_array_equal(placed.angles, after.angles)  # nothing turned
    pts = _points(skeleton, placed)
    low = {n: pts[support_indices(skeleton, n)] for n in names}
    lowest = min(v[:, 1].min() for v in low.values())
    assert pts[:, 1].min() >= -1e-9
    assert lowest == pytest.approx(0.0, abs=1e-9) or pts[:, 1].min() == pytest.approx(0.0, abs=1e-9)
    # the toes stood on the floor before: those on it after keep their mean horizontal place
    toes_before = _points(skeleton, before)[[len(skeleton) + 3, len(skeleton) + 4]]
    toes_after = pts[[len(skeleton) + 3, len(skeleton) + 4]]
    down = [
        i for i, n in enumerate(names) if low[n][:, 1].min() <= 2.0 and np.argmin(low[n][:, 1]) == len(low[n]) - 1
    ]  # the toe is that foot's lowest point
    if len(down) == 2:
        mean_move = (toes_after - toes_before).mean(axis=0)
        assert abs(mean_move[0]) < 1e-9 and abs(mean_move[2]) < 1e-9


def _points(skeleton, pose):
    posed = forward_pose(skeleton, pose)
    return np.concatenate([posed.positions, posed.effectors])


def test_what_touches_the_floor(skeleton):
    assert floor_supports(skeleton, Pose.initial(skeleton)) == ("LANKLE", "RANKLE")
    kneel = apply_command(skeleton, Pose.initial(skeleton), LIB.get("KNEEL"), LIB).pose
    assert set(floor_supports(skeleton, kneel)) == {"LANKLE", "RKNEE"}


def test_a_support_alone_puts_a_floating_body_down(skeleton):
    p = Pose.initial(skeleton)
    p.root = p.root + np.array([5.0, 30.0, -2.0])
    down = apply_operation(skeleton, p, Support(("LANKLE", "RANKLE"))).pose
    np.testing.assert_allclose(down.root, [5.0, p.root[1] - 30.0, -2.0], atol=1e-9)
