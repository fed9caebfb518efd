"""OpenGL entry points moderngl does not expose, taken from eglGetProcAddress for the shared
EGL context (:func:`aohm.render.offscreen.standalone_context`): reading pixels with pack
options (:mod:`aohm.render.readback`)."""

from __future__ import annotations

import ctypes

from aohm.render.offscreen import context_is_egl

_INT = ctypes.c_int
_UINT = ctypes.c_uint
_SIGNATURES = {   # name: (result, arguments)
    "glReadPixels": (None, (_INT, _INT, _INT, _INT, _UINT, _UINT, ctypes.c_void_p)),
    "glPixelStorei": (None, (_UINT, _INT)),
}
_FUNCTIONS = None


def functions(ctx) -> dict | None:
    """{name: callable} for ``ctx`` when it is the shared EGL context, else None."""
    global _FUNCTIONS

    if not context_is_egl(ctx):
        return None
    if _FUNCTIONS is None:
        _FUNCTIONS = {}
        try:
            egl = ctypes.CDLL("libEGL.so.1")
            egl.eglGetProcAddress.restype = ctypes.c_void_p
            egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
            for name, (result, args) in _SIGNATURES.items():
                address = egl.eglGetProcAddress(name.encode())
                if not address:
                    raise OSError(name)
                _FUNCTIONS[name] = ctypes.CFUNCTYPE(result, *args)(address)
        except (OSError, AttributeError):
            _FUNCTIONS = {}
    return _FUNCTIONS or None
