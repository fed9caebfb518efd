"""The OpenGL and EGL calls moderngl does not expose, through PyOpenGL: reading pixels with
pack options (:mod:`aohm.render.readback`) and leaving no EGL context current
(:mod:`aohm.render.offscreen`).

PyOpenGL is imported here only, on first use: the commands that draw nothing (``aohm info``,
``aohm check``, ...) never load it, and the core stays free of OpenGL (the import-linter
contract in pyproject.toml).

Which binding PyOpenGL uses (GLX or EGL) is fixed once per process, when it is first imported,
from ``PYOPENGL_PLATFORM``. PyOpenGL 3.1 takes GLX on Linux unless told, even without an X
display. Every context of ours is moderngl's standalone one: EGL in the window too (the canvas
draws off screen and Qt paints the picture as an image, no GLX of Qt's own), GLX only where
EGL is missing. So the first import is told ``egl`` for an EGL context and left to its GLX
default otherwise; a ``PYOPENGL_PLATFORM`` the user set wins, and the variable is put back as
it was, so nothing started from here (ffmpeg) sees it. (PyOpenGL 4 looks up at each call which
of the two owns the current context, and both names select that one platform.) With libglvnd,
as on Mesa, GL calls reach the current context through either binding anyway.
"""

from __future__ import annotations

import os
import sys

_GL = None  # the calls once loaded; False: PyOpenGL cannot be loaded here


class GLCalls:
    """PyOpenGL's bindings of the few GL 1.0 calls and enums the readback uses.

    Its raw layer (``OpenGL.raw.GL``): the same checked calls (glGetError after each, a
    ``GLError`` raised) as ``OpenGL.GL``, whose import of every GL version's wrappers took
    125–400 ms here, on the editor's way to its first picture; all this needs, PyOpenGL's
    platform and error modules included, took about 50 ms (``python -X importtime``)."""

    def __init__(self):
        from OpenGL.error import Error
        from OpenGL.raw.GL.MESA.pack_invert import GL_PACK_INVERT_MESA
        from OpenGL.raw.GL.VERSION import GL_1_0

        self.GL_1_0 = GL_1_0
        self.glGetError, self.glPixelStorei, self.glReadPixels = (
            GL_1_0.glGetError,
            GL_1_0.glPixelStorei,
            GL_1_0.glReadPixels,
        )
        self.GL_NO_ERROR, self.GL_RGBA = GL_1_0.GL_NO_ERROR, GL_1_0.GL_RGBA
        self.GL_UNSIGNED_BYTE = GL_1_0.GL_UNSIGNED_BYTE
        self.GL_PACK_ALIGNMENT, self.GL_PACK_ROW_LENGTH = GL_1_0.GL_PACK_ALIGNMENT, GL_1_0.GL_PACK_ROW_LENGTH
        self.GL_PACK_INVERT_MESA = GL_PACK_INVERT_MESA
        self.errors = (Error,)  # GLError for a failed call; NullFunctionError for one GL lacks

    def describe(self, e: BaseException) -> str:
        """``GL_INVALID_OPERATION in glReadPixels``: the error's name and the call that raised it."""
        code = getattr(e, "err", None)
        name = None
        for n in (
            "GL_INVALID_ENUM",
            "GL_INVALID_VALUE",
            "GL_INVALID_OPERATION",
            "GL_STACK_OVERFLOW",
            "GL_STACK_UNDERFLOW",
            "GL_OUT_OF_MEMORY",
        ):
            if code is not None and int(getattr(self.GL_1_0, n)) == code:
                name = n
        if name is None:
            name = (
                "GL_INVALID_FRAMEBUFFER_OPERATION"
                if code == 0x0506
                else (f"error 0x{code:04X}" if isinstance(code, int) else type(e).__name__)
            )
        operation = getattr(getattr(e, "baseOperation", None), "__name__", None)
        return f"{name} in {operation}" if operation else name


def opengl(egl: bool) -> GLCalls | None:
    """The calls, or None where PyOpenGL or the GL library is missing.

    ``egl``: the context they will be called for is an EGL one (the binding chosen on first use).
    """
    global _GL
    if _GL is None:
        told = egl and "PYOPENGL_PLATFORM" not in os.environ and "OpenGL.platform" not in sys.modules
        if told:
            os.environ["PYOPENGL_PLATFORM"] = "egl"
        try:
            _GL = GLCalls()
        except Exception:  # ImportError; OSError or others from loading the GL library
            _GL = False
        finally:
            if told:
                del os.environ["PYOPENGL_PLATFORM"]
    return _GL or None


def release_egl_current() -> None:
    """Leave no EGL context current on this thread (nothing to do where EGL is missing)."""
    if opengl(egl=True) is None:
        return
    try:
        from OpenGL.raw.EGL._types import EGL_NO_CONTEXT, EGL_NO_SURFACE
        from OpenGL.raw.EGL.VERSION.EGL_1_0 import eglGetCurrentDisplay, eglMakeCurrent

        display = eglGetCurrentDisplay()
        if display:
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT)
    except Exception:  # no libEGL, or PyOpenGL without its EGL binding: nothing was made current there
        return
