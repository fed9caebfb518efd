"""Shaded solid and X-ray from the View menu."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")


@pytest.fixture
def window(open_window):
    return open_window()


def test_solid_and_xray_change_the_picture_and_xray_brings_the_solid_boxes(window):
    c = window.canvas
    if c.grab_image() is not None and c.gl_error:
        pytest.skip(c.gl_error)
    wire = c.grab_image()
    window.actions["solid"].trigger()
    assert c.scene.solid
    solid = c.grab_image()
    assert (solid != wire).any()
    window.actions["solid"].trigger()
    window.actions["xray"].trigger()  # X-ray on its own shows the solid boxes, see-through
    assert c.scene.solid and c.scene.xray and window.actions["solid"].isChecked()
    xray = c.grab_image()
    assert (xray != solid).any() and (xray != wire).any()
    assert window.actions["xray"].shortcut().toString() == "Alt+Z"
    bg = np.round(np.asarray(c.scene.theme.background) * 255)
    covered = lambda img: (np.abs(img.astype(int) - bg).sum(-1) > 12).mean()  # noqa: E731
    assert covered(solid) > covered(wire)
