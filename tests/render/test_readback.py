"""Reading the picture back (aohm.render.readback) through PyOpenGL: rectangles read straight
into their place in the picture give the pixels of a whole readback, and a GL error on the way
is the program's own RenderError with a message, the pack state put back after it."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from aohm.render import gl_calls
from aohm.render.offscreen import OffscreenRenderer, RenderError, framed_views
from aohm.render.readback import PictureReader
from aohm.render.scene import Scene

W, H = 160, 120


@pytest.fixture(scope="module")
def drawn(gl, skeleton):
    """A framebuffer holding the figure in four views, and moderngl's own reading of it, rows
    flipped to the top first by numpy (the independent computation)."""
    r = OffscreenRenderer(W, H, ctx=gl)
    scene = Scene(skeleton)
    r.draw_only(scene, framed_views(scene, W, H))
    with gl:
        raw = r.fbo.read(components=4, alignment=1)
    expected = np.frombuffer(raw, np.uint8).reshape(H, W, 4)[::-1].copy()
    assert len(np.unique(expected.reshape(-1, 4), axis=0)) > 3  # a picture, not a flat colour
    yield r, expected
    r.release()


def direct_reader(gl):
    reader = PictureReader(gl)
    if not reader.direct:
        pytest.skip("no GL_MESA_pack_invert or no PyOpenGL here: only moderngl's reading")
    return reader


def fallback_reader(gl, monkeypatch):
    monkeypatch.setattr(gl_calls, "opengl", lambda egl: None)  # as where PyOpenGL is missing
    reader = PictureReader(gl)
    assert not reader.direct
    return reader


rect = st.tuples(st.integers(0, W - 1), st.integers(0, H - 1), st.integers(0, W), st.integers(0, H)).map(
    lambda r: (r[0], r[1], min(r[2], W - r[0]), min(r[3], H - r[1]))
)


def read_pictures(gl, reader, fbo, rects):
    full = np.zeros((H, W, 4), np.uint8)
    part = np.full((H, W, 4), 7, np.uint8)  # what a rectangle does not cover stays as it was
    with gl:
        reader.read(fbo, full)
        reader.read(fbo, part, rects)
    return full, part


def covered(rects):
    """Which pixels (rows from the top) the GL rectangles (rows from the bottom) cover."""
    mask = np.zeros((H, W), bool)
    for x, y, w, h in rects:
        mask[H - y - h : H - y, x : x + w] = True
    return mask


@settings(max_examples=30, deadline=None)
@given(rects=st.lists(rect, min_size=1, max_size=5))
def test_a_partial_readback_gives_the_pixels_of_a_full_readback(gl, drawn, rects):
    fbo, expected = drawn[0].fbo, drawn[1]
    full, part = read_pictures(gl, direct_reader(gl), fbo, rects)
    assert np.array_equal(full, expected)
    mask = covered(rects)
    assert np.array_equal(part[mask], full[mask])
    assert (part[~mask] == 7).all()


def test_the_direct_and_the_moderngl_readbacks_agree(gl, drawn, monkeypatch):
    fbo, expected = drawn[0].fbo, drawn[1]
    rects = [(0, 0, W, 10), (30, 40, 50, 33), (W - 1, H - 1, 1, 1)]
    direct = read_pictures(gl, direct_reader(gl), fbo, rects)
    fallback = read_pictures(gl, fallback_reader(gl, monkeypatch), fbo, rects)
    for a, b in zip(direct, fallback):
        assert np.array_equal(a, b)
    assert np.array_equal(fallback[0], expected)


def test_a_gl_error_in_the_readback_is_a_render_error_and_the_next_read_works(gl, drawn):
    reader = direct_reader(gl)
    with gl:
        depth = gl.depth_renderbuffer((W, H))
        no_colour = gl.framebuffer(depth_attachment=depth)  # nothing to read RGBA from
        try:
            why = r"could not read the picture back \(GL_INVALID_OPERATION in glReadPixels\)"
            with pytest.raises(RenderError, match=why):
                reader.read(no_colour, np.zeros((H, W, 4), np.uint8))
        finally:
            no_colour.release()
            depth.release()
    # the pack state was put back: the exporter's reading (GL's defaults) and ours still right
    full, part = read_pictures(gl, reader, drawn[0].fbo, [(5, 6, 70, 50)])
    assert np.array_equal(full, drawn[1])
    with gl:
        raw = drawn[0].fbo.read(components=4, alignment=1)
    assert np.array_equal(np.frombuffer(raw, np.uint8).reshape(H, W, 4)[::-1], drawn[1])


@pytest.mark.parametrize("bad", [(W - 5, 0, 10, 10), (0, H - 1, 4, 2), (-1, 0, 4, 4), (0, 0, -2, 4)])
def test_a_rectangle_past_the_picture_is_refused_before_any_pixel_is_written(gl, drawn, bad, monkeypatch):
    for reader in (PictureReader(gl), fallback_reader(gl, monkeypatch)):
        out = np.zeros((H, W, 4), np.uint8)
        with gl, pytest.raises(RenderError, match="not inside the 160×120 picture"):
            reader.read(drawn[0].fbo, out, [(0, 0, 8, 8), bad])
        assert not out.any()
