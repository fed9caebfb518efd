"""Undoable layer edits in the editor."""

from __future__ import annotations

import numpy as np

from aohm.editor.capture_edits import SpreadEdit
from aohm.editor.commands import History, RotateJoint, new_gesture
from aohm.editor.layer_commands import AddLayer, MoveLayer, MuteLayer, RemoveLayer, RenameLayer, SetLayerWeight
from aohm.editor.session import Session
from aohm.interp.layers import layer_of_edit
from aohm.motion.walk import walk


def session_with_layer(skeleton):
    s = Session(walk(skeleton, steps=4))
    before = s.film.load_frame(20)
    after = before.copy()
    after.angles[skeleton.index["RSHOULDER"], 0] += 40
    lay = layer_of_edit(s.film, "arm", before, after, 20, 15, 30, 5)
    return s, lay


def test_add_reweight_mute_remove_and_undo_give_the_frames_back_to_the_bit(skeleton):
    s, lay = session_with_layer(skeleton)
    h = History()
    plain = s.film.angles.copy()
    h.push(AddLayer(s, lay))
    layered = s.film.angles.copy()
    assert not np.array_equal(layered, plain)
    g = new_gesture("weight")
    for w in (0.8, 0.5, 0.3):  # one slider drag: one step
        h.push(SetLayerWeight(s, "arm", w, gesture=g))
    assert len(h.done) == 2 and s.film.layers[0].weight == 0.3
    h.push(MuteLayer(s, "arm"))
    assert np.array_equal(s.film.angles, plain)
    h.push(RenameLayer(s, "arm", "reach"))
    h.push(RemoveLayer(s, "reach"))
    assert s.film.layers is None and np.array_equal(s.film.angles, plain)
    for _ in range(3):
        h.undo()
    assert s.film.layers[0].weight == 0.3
    h.undo()
    assert np.array_equal(s.film.angles, layered)
    h.undo()
    assert np.array_equal(s.film.angles, plain) and s.film.layers is None
    h.redo()
    assert np.array_equal(s.film.angles, layered)


def test_a_pose_edit_under_a_layer_is_undone_exactly(skeleton):
    s, lay = session_with_layer(skeleton)
    h = History()
    h.push(AddLayer(s, lay))
    layered = s.film.angles.copy()
    s.go_to(17)
    j = skeleton.index["LSHOULDER"]
    h.push(RotateJoint(s, j, 0, float(s.pose.angles[j, 0]) + 10))
    assert s.film.angles[16, j, 0] == s.pose.angles[j, 0]
    h.undo()
    assert np.array_equal(s.film.angles, layered)


def test_layers_reorder(skeleton):
    s, lay = session_with_layer(skeleton)
    h = History()
    h.push(AddLayer(s, lay))
    h.push(AddLayer(s, lay.with_(name="second")))
    h.push(MoveLayer(s, "second", 0))
    assert [x.name for x in s.film.layers] == ["second", "arm"]
    h.undo()
    assert [x.name for x in s.film.layers] == ["arm", "second"]


def test_spread_last_edit_makes_a_layer_that_can_be_removed(skeleton):
    s = Session(walk(skeleton, steps=4))
    h = History()
    plain = s.film.angles.copy()
    s.go_to(20)
    j = skeleton.index["RELBOW"]
    edit = h.push(RotateJoint(s, j, 0, float(s.pose.angles[j, 0]) + 20))
    h.push(SpreadEdit(s, edit, 15, 25, 4))
    assert [x.name for x in s.film.layers] == ["spread-1"]
    assert s.film.angles[19, j, 0] == s.pose.angles[j, 0]
    h.push(RemoveLayer(s, "spread-1"))
    assert np.array_equal(s.film.angles, plain)


def test_a_pose_edit_into_the_active_layer_keys_the_layer_not_the_base(skeleton):
    from aohm.editor.layer_commands import LayerKeyEdit
    from aohm.kinematics.fk import forward_film
    from aohm.model.film import Film

    for blend in ("additive", "override"):
        s, lay = session_with_layer(skeleton)
        h = History()
        h.push(AddLayer(s, lay.with_(blend=blend, weight=0.7) if blend == "additive" else lay.with_(blend=blend)))
        base = s.film.base_angles.copy(), s.film.base_roots.copy()
        s.go_to(17)
        j = skeleton.index["LSHOULDER"]
        g = new_gesture("drag")
        for step in (5, 10, 15):
            edit = RotateJoint(s, j, 0, float(s.film.angles[16, j, 0]) + 5, gesture=g)
            h.push(LayerKeyEdit(s, edit, "arm"))
            want = Film(skeleton, edit.after.root[None], edit.after.angles[None])
            got = forward_film(s.film).positions[16]
            assert abs(got - forward_film(want).positions[0]).max() <= 1e-9, (blend, step)
        assert len(h.done) == 2  # the drag is one step
        assert np.array_equal(s.film.base_angles, base[0]) and np.array_equal(s.film.base_roots, base[1])
        assert 16 in s.film.layers[0].key_frames and s.film.layers[0].joints[j]
        h.undo()
        assert list(s.film.layers[0].key_frames) == list(lay.key_frames)


def test_an_edit_spread_onto_frames_nearer_a_limit_stops_each_joint_at_its_limits(skeleton):
    """The monkey found it: RELBOW straightened by 40° on one frame of a walk and spread over
    frames whose elbow is straighter already went to θ = -40°, outside 0-145°. Each joint of
    each frame stops at its limit; the frames and joints the layer does not reach keep the base."""
    from aohm.model.pose import limit_mask

    s = Session(walk(skeleton, steps=4))
    h = History()
    plain = s.film.angles.copy()
    j = skeleton.index["RELBOW"]
    bent = int(np.argmax(plain[:, j, 0])) + 1  # the frame where the elbow bends most
    s.go_to(bent)
    edit = h.push(RotateJoint(s, j, 0, 0.0))  # straightened there: the biggest offset
    h.push(SpreadEdit(s, edit, 1, len(s.film), 0))
    assert limit_mask(skeleton, s.film.angles).all()
    assert s.film.angles[:, j, 0].min() == 0.0  # the straighter frames stop at 0°
    others = [k for k in range(len(skeleton)) if k != j]
    assert np.array_equal(s.film.angles[:, others], plain[:, others])
