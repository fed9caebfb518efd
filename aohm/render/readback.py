"""Reading the canvas's pictures back from OpenGL into one numpy array, rows from the top.

glReadPixels returns rows bottom up, and the canvas used to flip them while Qt painted the
picture (a transformed drawImage: 0.7 ms a frame at 1000×800 against 0.2 ms untransformed)
after reading the whole picture into a new bytes object every frame. Mesa's
GL_MESA_pack_invert hands the rows over top down at no cost, and GL_PACK_ROW_LENGTH lets a
rectangle of the picture be read straight into its place in the array, so a partial redraw
(:mod:`aohm.render.damage`) reads back only what it drew. Those two are calls moderngl does not
have; they go through PyOpenGL (:mod:`aohm.render.gl_calls`), given the address of the
rectangle's first pixel in the array, so nothing is copied. Where the extension or PyOpenGL is
missing, moderngl reads the rectangle and numpy flips it into place.

A GL error on the way (PyOpenGL checks each call) is a :class:`RenderError` naming the error and
the call, and the pack state is put back: the context is shared with the exporter, whose reads
expect GL's defaults.
"""

from __future__ import annotations

from ctypes import c_void_p

import numpy as np

from aohm.render import gl_calls
from aohm.render.offscreen import RenderError, context_is_egl


class PictureReader:
    """Reads rectangles of a framebuffer into an (H, W, 4) uint8 array, row 0 at the top."""

    def __init__(self, ctx):
        self.ctx = ctx
        self._gl = gl_calls.opengl(egl=context_is_egl(ctx)) if "GL_MESA_pack_invert" in ctx.extensions else None

    @property
    def direct(self) -> bool:
        """True when rows are read top down straight into the array (no copy, no flip)."""
        return self._gl is not None

    def read(self, fbo, out: np.ndarray, rects=None) -> None:
        """Copy ``rects`` ((x, y, w, h), GL rows from the bottom; None: everything) of ``fbo``
        (the context current) into ``out``, the picture's (H, W, 4) array."""
        import moderngl

        height, width = out.shape[:2]
        if out.shape != (height, width, 4) or out.dtype != np.uint8 or not out.flags.c_contiguous:
            raise ValueError("the picture must be one C-ordered (H, W, 4) uint8 array")
        if rects is None:
            rects = [(0, 0, width, height)]
        rects = [tuple(int(v) for v in r) for r in rects]
        for x, y, w, h in rects:
            # a rectangle past the picture's edge would be written past the array's memory
            if x < 0 or y < 0 or w < 0 or h < 0 or x + w > width or y + h > height:
                raise RenderError(f"the rectangle {w}×{h} at ({x}, {y}) is not inside the {width}×{height} picture")
        fbo.use()
        if self._gl is None:
            try:
                for x, y, w, h in rects:
                    raw = fbo.read(viewport=(x, y, w, h), components=4, alignment=1)
                    top = height - y - h
                    out[top : top + h, x : x + w] = np.frombuffer(raw, np.uint8).reshape(h, w, 4)[::-1]
            except (moderngl.Error, ValueError) as e:
                raise RenderError(f"OpenGL could not read the picture back: {e}") from None
            return
        gl = self._gl
        base = out.ctypes.data
        # PyOpenGL checks glGetError after each call: an error the drawing left pending (moderngl
        # checks none) would be blamed on the first call here, so it is taken off first
        for _ in range(8):
            if gl.glGetError() == gl.GL_NO_ERROR:
                break
        try:
            try:
                gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
                gl.glPixelStorei(gl.GL_PACK_ROW_LENGTH, width)
                gl.glPixelStorei(gl.GL_PACK_INVERT_MESA, 1)
                for x, y, w, h in rects:
                    top = height - y - h  # the rectangle's first row, counted from the top
                    gl.glReadPixels(x, y, w, h, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE, c_void_p(base + (top * width + x) * 4))
            finally:
                # the context is shared with the exporter, whose reads expect GL's defaults
                gl.glPixelStorei(gl.GL_PACK_INVERT_MESA, 0)
                gl.glPixelStorei(gl.GL_PACK_ROW_LENGTH, 0)
        except gl.errors as e:
            raise RenderError(f"OpenGL could not read the picture back ({gl.describe(e)})") from None
