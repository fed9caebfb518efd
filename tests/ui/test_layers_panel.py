"""The Layers panel in the window."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt

from aohm.editor.layer_commands import AddLayer
from aohm.editor.session import Session
from aohm.interp.layers import layer_of_edit
from aohm.motion.walk import walk


def window_with_layer(open_window, skeleton):
    s = Session(walk(skeleton, steps=4))
    w = open_window(session=s)
    before = s.film.load_frame(20)
    after = before.copy()
    after.angles[skeleton.index["RSHOULDER"], 0] += 40
    plain = s.film.angles.copy()
    assert w.push(lambda: AddLayer(s, layer_of_edit(s.film, "arm", before, after, 20, 15, 30, 5))) is not None
    w.actions["layers"].trigger()
    return w, plain


def test_the_weight_slider_reweights_the_layer_in_one_undo_step(open_window, skeleton, qtbot):
    w, plain = window_with_layer(open_window, skeleton)
    panel = w.layers_panel
    assert panel.isVisible() and panel.list.count() == 1
    layered = w.session.film.angles.copy()
    steps = w.undo_stack.index()
    slider = panel.slider
    slider.setSliderDown(True)
    panel._drag_begins()
    for v in (800, 500, 250):
        slider.setValue(v)
    slider.setSliderDown(False)
    panel._drag_ends()
    assert w.session.film.layers[0].weight == 0.25
    assert w.undo_stack.index() == steps + 1  # the drag is one step
    assert not np.array_equal(w.session.film.angles, layered)
    w.undo_stack.undo()
    assert w.session.film.layers[0].weight == 1.0
    assert np.array_equal(w.session.film.angles, layered)
    assert slider.value() == 1000


def test_mute_solo_rename_delete_and_the_active_layer(open_window, skeleton, qtbot):
    w, plain = window_with_layer(open_window, skeleton)
    panel = w.layers_panel
    qtbot.mouseClick(panel.buttons["mute"], Qt.LeftButton)
    assert w.session.film.layers[0].mute and np.array_equal(w.session.film.angles, plain)
    qtbot.mouseClick(panel.buttons["mute"], Qt.LeftButton)
    assert not w.session.film.layers[0].mute
    qtbot.mouseClick(panel.buttons["solo"], Qt.LeftButton)
    assert w.session.film.layers[0].solo
    panel.active.setCurrentText("arm")
    assert panel.rename("reach") is not None and w.session.film.layers[0].name == "reach"
    assert panel.active_layer == "reach"  # the active layer keeps being active, renamed
    # with the layer active, a rotation keys the layer, not the keys beneath
    base = w.session.film.base_angles.copy()
    w.session.go_to(18)
    j = skeleton.index["LSHOULDER"]
    assert w.rotate(j, 0, float(w.session.pose.angles[j, 0]) + 10.0) is not None
    assert np.array_equal(w.session.film.base_angles, base)
    assert 17 in w.session.film.layers[0].key_frames
    assert w.session.film.angles[17, j, 0] == w.session.pose.angles[j, 0]
    qtbot.mouseClick(panel.buttons["delete"], Qt.LeftButton)
    assert w.session.film.layers is None and panel.list.count() == 0 and panel.active_layer is None
