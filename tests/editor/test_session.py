"""The editing session: navigation, selection, events, unsaved-changes tracking, saving."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from aohm.editor import commands as C
from aohm.editor.events import Event
from aohm.editor.session import Session
from aohm.errors import AohmError, FrameNumberError, UnknownJoint
from aohm.io.film import load_film
from aohm.kinematics.fk import forward_pose
from aohm.model.film import Film


@pytest.fixture
def wave(data_dir):
    path = data_dir.parent / "films" / "wave.film"
    return Session(load_film(path), path=path)


def test_new_session_is_one_initial_frame_and_unmodified(skeleton):
    s = Session(skeleton=skeleton)
    assert len(s.film) == 1 and s.current == 1 and not s.modified
    assert s.status() == {
        "name": "untitled",
        "current": 1,
        "frames": 1,
        "keys": 1,
        "fps": 25.0,
        "modified": False,
        "is_key": True,
        "own_keys": [],
        "baked": False,
    }


def test_go_to_loads_the_frame_and_emits(wave):
    seen = []
    wave.events.frame.connect(lambda n: seen.append(("frame", n)))
    wave.events.pose.connect(lambda p: seen.append(("pose", p.angles.copy())))
    wave.go_to(3)
    assert wave.current == 3 and wave.pose == wave.film.load_frame(3)
    assert seen[0] == ("frame", 3) and np.array_equal(seen[1][1], wave.film.angles[2])
    with pytest.raises(FrameNumberError, match="1 to 5"):
        wave.go_to(6)
    assert wave.current == 3


def test_step_clamps_or_wraps(wave):
    wave.go_to(5)
    wave.step(1)
    assert wave.current == 5
    wave.step(1, wrap=True)
    assert wave.current == 1
    wave.step(-1)
    assert wave.current == 1


def test_selection_by_name_or_index(wave):
    got = []
    wave.events.selection.connect(got.append)
    wave.select("RELBOW")
    wave.select(wave.skeleton.joint_index("RELBOW"))  # same joint: no second event
    wave.select(None)
    assert got == [wave.skeleton.joint_index("RELBOW"), None]
    with pytest.raises(UnknownJoint):
        wave.select("ELBOW")


def test_joint_info_matches_forward_kinematics(wave):
    wave.go_to(2)
    info = wave.joint_info("RWRIST")
    posed = forward_pose(wave.skeleton, wave.pose)
    j = wave.skeleton.joint_index("RWRIST")
    assert np.allclose(info["position"], posed.positions[j])
    assert info["state"] == list(wave.pose.angles[j]) and info["name"] == "RWRIST"
    assert "polygon" in info["limits"]


def test_modified_follows_undo_to_the_saved_state(wave):
    h = C.History()
    flags = []
    wave.events.modified.connect(flags.append)
    h.push(C.RotateJoint(wave, "RELBOW", 0, 10))
    assert wave.modified
    h.undo()
    assert not wave.modified
    assert flags == [True, False]


def test_save_and_reload_round_trip_is_exact(wave, tmp_path):
    h = C.History()
    h.push(C.RotateJoint(wave, "RELBOW", 0, 12.345678901234))
    h.push(C.SaveFrame(wave))
    out = tmp_path / "edited.film"
    assert wave.save(out) == []
    assert not wave.modified and wave.path == out and wave.name == "edited.film"
    back = load_film(out)
    assert np.array_equal(back.angles, wave.film.angles) and np.array_equal(back.keys, wave.film.keys)
    h.undo()
    assert wave.modified  # undoing past the save is a change again


def test_a_failed_save_raises_and_leaves_the_old_file(wave, tmp_path):
    target = tmp_path / "keep.film"
    wave.save(target)
    text = target.read_text()
    C.History().push(C.RotateJoint(wave, "RELBOW", 0, 10))
    with pytest.raises(AohmError):
        wave.save(tmp_path / "no-such-dir" / "x.film")
    with pytest.raises(AohmError, match="unknown file kind"):
        wave.save(tmp_path / "x.txt")
    assert target.read_text() == text and wave.modified


def test_save_without_a_path_asks_for_one(skeleton):
    with pytest.raises(AohmError, match="choose a name"):
        Session(skeleton=skeleton).save()


def test_a_failing_view_does_not_stop_the_others():
    e = Event("test")
    got = []

    def broken(*_):
        raise RuntimeError("view bug")

    e.connect(broken)
    e.connect(got.append)
    e.emit(1)
    assert got == [1]


def test_the_editor_imports_no_qt():
    code = (
        "import sys, aohm.editor.commands, aohm.editor.session, aohm.editor.files;"
        "bad = [m for m in sys.modules if m.split('.')[0] in ('PySide6', 'shiboken6', 'moderngl', 'OpenGL')];"
        "print(bad); sys.exit(1 if bad else 0)"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_imported_figure_film_saves_with_embedded_figure(arm_skeleton, tmp_path):
    film = Film.single(arm_skeleton, figure="capture")  # a figure that is not a file on disk
    s = Session(film, name="capture.bvh")
    out = tmp_path / "arm.film"
    s.save(out)
    back = load_film(out)
    assert list(back.skeleton.names) == list(arm_skeleton.names)
    assert np.allclose(back.skeleton.rest_positions, arm_skeleton.rest_positions)


def test_undo_and_redo_around_a_save_track_the_saved_state_and_keep_the_file(wave, tmp_path):
    h = C.History()
    h.push(C.DeleteFrames(wave, 5))
    h.push(C.RotateJoint(wave, "RELBOW", 0, 10))
    out = tmp_path / "new.film"
    wave.save(out)
    h.undo()
    h.undo()
    assert wave.modified and wave.path == out  # undo does not un-rename the film
    h.redo()
    h.redo()
    assert not wave.modified  # back at exactly the saved state


def test_mark_saved_clears_modified_and_says_so():
    from aohm.editor import commands as C
    from aohm.editor.session import Session

    s = Session()
    C.History().push(C.RotateJoint(s, "RELBOW", 0, 20))
    seen = []
    s.events.modified.connect(seen.append)
    assert s.modified
    s.mark_saved()
    assert not s.modified and seen == [False]
    s.mark_saved()
    assert seen == [False]
