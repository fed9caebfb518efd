"""Reading the canvas's pictures back from OpenGL into one numpy array, rows from the top.

glReadPixels returns rows bottom up, and the canvas used to flip them while Qt painted the
picture (a transformed drawImage: 0.7 ms a frame at 1000×800 against 0.2 ms untransformed)
after reading the whole picture into a new bytes object every frame. Mesa's
GL_MESA_pack_invert hands the rows over top down at no cost, and GL_PACK_ROW_LENGTH lets a
rectangle of the picture be read straight into its place in the array, so a partial redraw
(:mod:`aohm.render.damage`) reads back only what it drew. Where the extension or the EGL entry
points are missing, moderngl reads the rectangle and numpy flips it into place.
"""

from __future__ import annotations

import numpy as np

from aohm.render.gl_calls import functions

GL_PACK_ROW_LENGTH = 0x0D02
GL_PACK_ALIGNMENT = 0x0D05
GL_PACK_INVERT_MESA = 0x8758
GL_RGBA = 0x1908
GL_UNSIGNED_BYTE = 0x1401

class PictureReader:
    """Reads rectangles of a framebuffer into an (H, W, 4) uint8 array, row 0 at the top."""

    def __init__(self, ctx):
        self.ctx = ctx
        gl = functions(ctx) if "GL_MESA_pack_invert" in ctx.extensions else None
        self._read, self._store = (gl["glReadPixels"], gl["glPixelStorei"]) if gl else (None, None)

    @property
    def direct(self) -> bool:
        """True when rows are read top down straight into the array (no copy, no flip)."""
        return self._read is not None

    def read(self, fbo, out: np.ndarray, rects=None) -> None:
        """Copy ``rects`` ((x, y, w, h), GL rows from the bottom; None: everything) of ``fbo``
        (the context current) into ``out``, the picture's (H, W, 4) array."""
        height, width = out.shape[:2]
        if rects is None:
            rects = [(0, 0, width, height)]
        fbo.use()
        if self._read is None:
            for x, y, w, h in rects:
                raw = fbo.read(viewport=(x, y, w, h), components=4, alignment=1)
                top = height - y - h
                out[top:top + h, x:x + w] = np.frombuffer(raw, np.uint8).reshape(h, w, 4)[::-1]
            return
        assert out.flags.c_contiguous and out.dtype == np.uint8
        base = out.ctypes.data
        store = self._store
        store(GL_PACK_ALIGNMENT, 1)
        store(GL_PACK_ROW_LENGTH, width)
        store(GL_PACK_INVERT_MESA, 1)
        try:
            for x, y, w, h in rects:
                top = height - y - h   # the rectangle's first row, counted from the top
                self._read(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, base + (top * width + x) * 4)
        finally:
            # the context is shared with the exporter, whose reads expect GL's defaults
            store(GL_PACK_INVERT_MESA, 0)
            store(GL_PACK_ROW_LENGTH, 0)
