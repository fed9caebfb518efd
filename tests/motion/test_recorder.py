"""DEFINE-COM: record, replay, relative vs absolute (thesis Appendix B, Fig. B.10)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.kinematics.fk import forward_pose
from aohm.model.pose import Pose
from aohm.motion.command import apply_command
from aohm.motion.library import load_library
from aohm.motion.operations import Call, Positioning, Rotation, Translation
from aohm.motion.recorder import Recorder, RecordingError, record_pose_change


@pytest.fixture
def library(tmp_path):
    lib, _ = load_library(user_path=tmp_path / "user.file")
    return lib


def _session(skeleton, library, recorder, start):
    """An animator's session: every level of operation, some given relative, some absolute."""
    pose = start
    for op in (
        Rotation("RKNEE", 1, 25.0),
        Rotation("LSHOULDER", 3, 10.0, relative=False),
        Translation(0.0, -3.0, 12.5),
        Call("BOW"),
        Positioning("RWRIST", 0.0, 15.0, 20.0, relative=True),
        Rotation("UPPERTORSO", 3, 7.25),
    ):
        r = recorder.perform(pose, op, library)
        assert not r.refused, r.refused
        pose = r.pose
    return pose


@pytest.mark.parametrize("relative", [True, False])
def test_replay_on_the_recording_pose_reproduces_the_recorded_pose_exactly(skeleton, library, relative):
    rec = Recorder(skeleton, relative=relative)
    rec.start()
    start = Pose.initial(skeleton)
    start.angles[skeleton.index["LKNEE"], 0] = 12.0
    recorded = _session(skeleton, library, rec, start)
    cmd = library.add_user(rec.done("MINE"))
    assert not rec.recording
    replay = apply_command(skeleton, start, cmd, library)
    assert not replay.refused
    assert np.array_equal(replay.pose.root, recorded.root)
    assert np.allclose(replay.pose.angles, recorded.angles, rtol=0, atol=1e-9)
    # what the positioning solved is reproduced by the same solve: exact on everything else
    same = np.ones(len(skeleton), bool)
    same[[skeleton.index[n] for n in ("RSHOULDER", "RELBOW")]] = False
    assert np.array_equal(replay.pose.angles[same], recorded.angles[same])


def test_relative_and_absolute_recordings_differ_elsewhere_as_they_should(skeleton, library):
    start = Pose.initial(skeleton)
    elsewhere = Pose.initial(skeleton)
    elsewhere.root = elsewhere.root + [30.0, 0.0, -40.0]
    j = skeleton.index["RKNEE"]
    elsewhere.angles[j, 0] = 20.0
    made = {}
    for relative in (True, False):
        rec = Recorder(skeleton, relative=relative)
        rec.start()
        pose = start
        for op in (Rotation("RKNEE", 1, 30.0), Translation(0.0, 0.0, 10.0)):
            pose = rec.perform(pose, op).pose
        made[relative] = rec.done("R" if relative else "A")
    rel = apply_command(skeleton, elsewhere, made[True]).pose
    ab = apply_command(skeleton, elsewhere, made[False]).pose
    assert rel.angles[j, 0] == 50.0 and ab.angles[j, 0] == 30.0  # change vs result
    assert np.array_equal(rel.root, elsewhere.root + [0, 0, 10])
    assert np.array_equal(ab.root, start.root + [0, 0, 10])


def test_refused_steps_are_not_recorded_and_cancel_drops_everything(skeleton):
    rec = Recorder(skeleton)
    rec.start()
    p = Pose.initial(skeleton)
    assert rec.perform(p, Rotation("RKNEE", 1, 500.0)).refused
    assert rec.operations == []
    rec.perform(p, Rotation("RKNEE", 1, 5.0))
    rec.cancel()
    assert not rec.recording and rec.operations == []
    with pytest.raises(RecordingError):
        rec.done("X")


def test_done_needs_something_recorded_and_a_name(skeleton):
    rec = Recorder(skeleton)
    rec.start()
    with pytest.raises(RecordingError, match="nothing"):
        rec.done("X")
    rec.record(Rotation("RKNEE", 1, 5.0))
    with pytest.raises(RecordingError, match="name"):
        rec.done("two words")


def test_switching_mode_mid_recording_and_free_edits(skeleton):
    rec = Recorder(skeleton, relative=True)
    rec.start()
    before = Pose.initial(skeleton)
    after = before.copy()
    after.angles[skeleton.index["NECK"], 0] = 20.0
    after.root = after.root + [0, 0, 5]
    record_pose_change(rec, before, after)
    rec.set_relative(False)
    rec.record(Rotation("NECK", 1, 5.0), after)  # relative op written as its result
    ops = rec.operations
    assert ops[0] == Translation(0.0, 0.0, 5.0, relative=True)
    assert ops[1] == Rotation("NECK", 1, 20.0, relative=True)
    assert ops[2] == Rotation("NECK", 1, 25.0, relative=False)
    cmd = rec.done("NOD")
    assert np.array_equal(apply_command(skeleton, before, cmd).pose.angles[skeleton.index["NECK"]], [25, 0, 0])


_ops = st.one_of(
    st.builds(
        Rotation,
        st.sampled_from(["RKNEE", "LELBOW", "NECK", "UPPERTORSO"]),
        st.just(1),
        st.floats(-20, 20, allow_subnormal=False),
        st.booleans(),
    ),
    st.builds(
        Rotation,
        st.sampled_from(["UPPERTORSO", "RSHOULDER", "WAIST"]),
        st.sampled_from([2, 3]),
        st.floats(-30, 30, allow_subnormal=False),
        st.booleans(),
    ),
    st.builds(Translation, st.floats(-50, 50), st.floats(-50, 50), st.floats(-50, 50), st.booleans()),
)


@settings(max_examples=40, deadline=None)
@given(
    ops=st.lists(_ops, min_size=1, max_size=8),
    relative=st.booleans(),
    start=st.floats(0.1, 30.0),
    root=st.floats(-1e3, 1e3),
)
def test_any_recording_replays_on_its_pose(skeleton, ops, relative, start, root):
    """Bit for bit when no step had to be rewritten into a change (absolute recordings, steps given
    relative); a relative recording of a 'set to' step is exact where floating point allows
    (current + change == target) and otherwise off by at most a rounding of the value."""
    rec = Recorder(skeleton, relative=relative)
    rec.start()
    pose = Pose.initial(skeleton)
    pose.angles[skeleton.index["RKNEE"], 0] = start
    pose.root = pose.root + [root / 3, 0.0, root]
    first = pose
    for op in ops:
        pose = rec.perform(pose, op).pose
    if not rec.operations:
        return
    replay = apply_command(skeleton, first, rec.done("X")).pose
    if not relative or all(op.relative for op in ops):
        assert np.array_equal(replay.root, pose.root)
        assert np.array_equal(replay.angles, pose.angles)
    else:
        # the same pose: states may differ only where the parameters are degenerate (φ is
        # free on the pole), so compare where every joint is in the world
        assert np.allclose(replay.root, pose.root, rtol=1e-15, atol=1e-12)
        a, b = forward_pose(skeleton, replay), forward_pose(skeleton, pose)
        assert np.allclose(a.positions, b.positions, atol=1e-9)
        assert np.allclose(a.rotations, b.rotations, atol=1e-12)
