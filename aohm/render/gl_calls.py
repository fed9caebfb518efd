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

_GL = None   # the OpenGL.GL module once imported; False: PyOpenGL cannot be loaded here


def opengl(egl: bool):
    """PyOpenGL's ``OpenGL.GL`` module, or None where PyOpenGL or the GL library is missing.

    ``egl``: the context it will be called for is an EGL one (the binding chosen on first use).
    """
    global _GL
    if _GL is None:
        told = egl and "PYOPENGL_PLATFORM" not in os.environ and "OpenGL.platform" not in sys.modules
        if told:
            os.environ["PYOPENGL_PLATFORM"] = "egl"
        try:
            from OpenGL import GL
        except Exception:   # ImportError; OSError or others from loading the GL library
            _GL = False
        else:
            _GL = GL
        finally:
            if told:
                del os.environ["PYOPENGL_PLATFORM"]
    return _GL or None


def gl_errors() -> tuple[type[BaseException], ...]:
    """The exceptions PyOpenGL raises for a failed call (none when it is not loaded)."""
    if not _GL:
        return ()
    from OpenGL.error import Error

    return (Error,)


def describe_gl_error(e: BaseException) -> str:
    """``GL_INVALID_OPERATION in glReadPixels``: the error's name and the call that raised it."""
    gl = _GL or None
    code = getattr(e, "err", None)
    name = None
    if gl is not None and code is not None:
        for n in ("GL_INVALID_ENUM", "GL_INVALID_VALUE", "GL_INVALID_OPERATION", "GL_STACK_OVERFLOW",
                  "GL_STACK_UNDERFLOW", "GL_OUT_OF_MEMORY", "GL_INVALID_FRAMEBUFFER_OPERATION"):
            if int(getattr(gl, n)) == code:
                name = n
                break
    if name is None:
        name = f"error 0x{code:04X}" if isinstance(code, int) else type(e).__name__
    operation = getattr(getattr(e, "baseOperation", None), "__name__", None)
    return f"{name} in {operation}" if operation else name


def release_egl_current() -> None:
    """Leave no EGL context current on this thread (nothing to do where EGL is missing)."""
    if opengl(egl=True) is None:
        return
    try:
        from OpenGL import EGL

        display = EGL.eglGetCurrentDisplay()
        if display:
            EGL.eglMakeCurrent(display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)
    except Exception:   # no libEGL, or PyOpenGL without its EGL binding: nothing was made current there
        return
