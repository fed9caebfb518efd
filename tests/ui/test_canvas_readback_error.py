"""A GL error while the canvas reads its picture back is said in the window's message bar, once,
and the canvas draws again when the readback works again: no traceback into Qt."""

import numpy as np
import pytest

from aohm.render.offscreen import RenderError
from aohm.render.readback import PictureReader

WHY = "OpenGL could not read the picture back (GL_INVALID_OPERATION in glReadPixels)"


def test_a_readback_error_is_a_message_and_the_canvas_recovers(open_window, qtbot, monkeypatch):
    w = open_window()
    canvas = w.canvas
    before = canvas.grab_image()
    if canvas.gl_error:
        pytest.skip(canvas.gl_error)
    qtbot.wait(400)  # past the window's own look at the canvas, 300 ms after it is shown
    said = []
    w.session.events.message.connect(lambda text, level: said.append((text, level)))
    works = PictureReader.read
    failed, read = [], []

    def broken(self, fbo, out, rects=None):
        failed.append(rects)
        raise RenderError(WHY)

    def working(self, fbo, out, rects=None):
        read.append(rects)
        return works(self, fbo, out, rects)

    monkeypatch.setattr(PictureReader, "read", broken)
    canvas.update()
    qtbot.waitUntil(lambda: len(failed) == 1, timeout=3000)
    qtbot.wait(100)  # Qt paints on: the failure is neither retried nor said again until a change
    assert said == [(f"the 3-D view cannot draw: {WHY}", "error")]
    assert canvas.gl_error == WHY and len(failed) == 1
    canvas.update()
    qtbot.waitUntil(lambda: len(failed) == 2, timeout=3000)
    assert len(said) == 1  # the same message is not said on every picture

    monkeypatch.setattr(PictureReader, "read", working)
    after = canvas.grab_image()
    assert canvas.gl_error is None
    assert read[0] is None  # the first picture after the failure is read whole
    np.testing.assert_array_equal(after, before)
