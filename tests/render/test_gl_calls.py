"""PyOpenGL is loaded by drawing only (aohm.render.gl_calls), and where there is no EGL the GLX
context moderngl falls back on still draws and reads its pictures back."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
FILM = str(ROOT / "films" / "wave.film")


def run(code, *args, env=None):
    env = dict(os.environ if env is None else env)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    return subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, cwd=ROOT, timeout=120
    )


LOADED = (
    "import sys\nfrom aohm.cli import main\nstatus = main(sys.argv[1:])\n"
    "print('loaded', sorted({m.split('.')[0] for m in sys.modules} & {'OpenGL', 'moderngl'}), status)\n"
)


def test_aohm_info_loads_no_pyopengl():
    r = run(LOADED, "info", FILM)
    assert r.returncode == 0, r.stderr
    assert "loaded [] 0" in r.stdout, r.stdout + r.stderr


def test_rendering_a_picture_loads_pyopengl_and_says_nothing_of_it(tmp_path, gl):
    """The check above is not vacuous: drawing does load PyOpenGL (to release the EGL context),
    and quietly (no warning about PyOpenGL-accelerate, no platform note) on the way."""
    r = run(LOADED, "render", FILM, "-o", str(tmp_path / "a.png"), "--size", "64x48", "--quiet")
    assert r.returncode == 0, r.stderr
    assert "loaded ['OpenGL', 'moderngl'] 0" in r.stdout, r.stdout + r.stderr
    assert r.stderr == ""
    assert "PYOPENGL_PLATFORM" not in r.stdout


GLX = """
import json, sys
import moderngl
import numpy as np

made = moderngl.create_standalone_context


def no_egl(*args, **kw):   # a machine with GLX only
    if kw.get("backend") == "egl":
        raise Exception("no EGL display")
    return made(*args, **kw)


moderngl.create_standalone_context = no_egl
from aohm.io.figure import default_skeleton
from aohm.render.offscreen import OffscreenRenderer, context_is_egl, framed_views, standalone_context
from aohm.render.readback import PictureReader
from aohm.render.scene import Scene

ctx = standalone_context()
r = OffscreenRenderer(160, 120, ctx=ctx)
scene = Scene(default_skeleton())
views = framed_views(scene, 160, 120)
exported = r.render(scene, views)
with ctx:
    reader = PictureReader(ctx)
    full = np.zeros((120, 160, 4), np.uint8)
    reader.read(r.fbo, full)
    part = np.zeros_like(full)
    reader.read(r.fbo, part, [(0, 0, 160, 30), (20, 30, 100, 90)])   # GL rows from the bottom
np.save(sys.argv[1], exported)
print(json.dumps({"egl": context_is_egl(ctx), "direct": reader.direct,
                  "same": bool(np.array_equal(full[:, :, :3], exported)),
                  "partial": bool(np.array_equal(part[90:], full[90:])
                                  and np.array_equal(part[:90, 20:120], full[:90, 20:120])),
                  "untouched": bool((part[:90, :20] == 0).all() and (part[:90, 120:] == 0).all())}))
"""


def test_without_egl_the_glx_context_draws_and_reads_back(tmp_path, gl, skeleton):
    import json

    from aohm.render.offscreen import OffscreenRenderer, framed_views
    from aohm.render.scene import Scene

    if not os.environ.get("DISPLAY"):
        pytest.skip("GLX needs an X display (pytest-xvfb gives one)")
    r = run(GLX, str(tmp_path / "glx.npy"))
    if r.returncode != 0 and "OpenGL is not available" in r.stderr:
        pytest.skip(f"no GLX on this X server: {r.stderr.strip().splitlines()[-1]}")
    assert r.returncode == 0, r.stderr
    said = json.loads(r.stdout.strip().splitlines()[-1])
    assert said == {"egl": False, "direct": said["direct"], "same": True, "partial": True, "untouched": True}
    # the same picture as the EGL context draws (both Mesa here; the same shaders)
    egl = OffscreenRenderer(160, 120, ctx=gl)
    try:
        scene = Scene(skeleton)
        on_egl = egl.render(scene, framed_views(scene, 160, 120))
    finally:
        egl.release()
    glx = np.load(tmp_path / "glx.npy")
    assert glx.shape == on_egl.shape
    assert np.abs(glx.astype(int) - on_egl).max() <= 1
