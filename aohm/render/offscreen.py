"""Off-screen drawing on a standalone EGL context: frames and films to numpy arrays, PNG,
numbered PNG folders (the thesis's raster films), animated GIF and MP4.

The same :class:`FigureRenderer` draws here as on screen. Encoding (imageio, imageio-ffmpeg)
lives in :mod:`aohm.io.raster`; this module only produces the pictures.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

from aohm.errors import AohmError
from aohm.io.raster import gif_step, raster_kind, write_raster
from aohm.model.film import Film
from aohm.render.scene import Scene
from aohm.render.views import Views

MAX_SIZE = 8192  # pixels per side; llvmpipe allows 16384 but a 16k² frame is 1 GB of RGBA


class RenderError(AohmError):
    """Rendering is impossible here (no OpenGL) or was asked for something it cannot draw."""


_CONTEXT = None
_EGL = False  # the shared context is an EGL one (else GLX: a machine without EGL)


def _release_egl_current() -> None:
    """Leave no EGL context current on this thread.

    libglvnd refuses to make a GLX context current (Qt's QOpenGLWidget under X) while an EGL
    one is, so the editor's canvas would go blank after an export. Off-screen work therefore
    runs inside ``with ctx:``, which makes the EGL context current and restores "none" after;
    only its creation leaves it current, and this undoes that (through PyOpenGL's EGL binding).
    """
    from aohm.render.gl_calls import release_egl_current

    release_egl_current()


def standalone_context():
    """The process's shared EGL context (created on first use, not left current)."""
    global _CONTEXT, _EGL
    if _CONTEXT is None:
        import moderngl  # here: the CLI imports this module; OpenGL loads only when drawing

        try:
            _CONTEXT = moderngl.create_standalone_context(backend="egl", require=330)
            _EGL = True
        except Exception as e:
            try:
                _CONTEXT = moderngl.create_standalone_context(require=330)
            except Exception:
                raise RenderError(f"OpenGL is not available for off-screen rendering: {e}") from None
        if _EGL:
            _release_egl_current()
    return _CONTEXT


def context_is_egl(ctx) -> bool:
    """Is ``ctx`` the shared context, made on EGL?"""
    return ctx is _CONTEXT and _EGL


def check_size(width, height) -> tuple[int, int]:
    try:
        w, h = int(width), int(height)
    except (TypeError, ValueError):
        raise RenderError(f"picture size must be whole pixels, not {width}×{height}") from None
    if w < 16 or h < 16:
        raise RenderError(f"picture size {w}×{h} is too small (at least 16×16 pixels)")
    if w > MAX_SIZE or h > MAX_SIZE:
        raise RenderError(f"picture size {w}×{h} is too large (at most {MAX_SIZE}×{MAX_SIZE} pixels)")
    return w, h


def parse_size(text: str) -> tuple[int, int]:
    """'640x480' (or '640×480') → (640, 480), checked."""
    parts = str(text).lower().replace("×", "x").split("x")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise RenderError(f"size {text!r} is not WIDTHxHEIGHT in pixels, e.g. 640x480")
    return check_size(*parts)


class OffscreenRenderer:
    """Draws scenes into an off-screen framebuffer of a fixed size and reads them back."""

    def __init__(self, width: int = 640, height: int = 480, ctx=None):
        from aohm.render.renderer import FigureRenderer  # here: moderngl, only when drawing

        self.width, self.height = check_size(width, height)
        self.ctx = ctx or standalone_context()
        with self.ctx:
            try:
                self._colour = self.ctx.renderbuffer((self.width, self.height), 4)
                self._depth = self.ctx.depth_renderbuffer((self.width, self.height))  # solid mode
                self.fbo = self.ctx.framebuffer(color_attachments=[self._colour], depth_attachment=self._depth)
            except Exception as e:
                raise RenderError(f"cannot make a {self.width}×{self.height} picture: {e}") from None
            self.renderer = FigureRenderer(self.ctx)

    @property
    def renderer_name(self) -> str:
        return self.renderer.renderer_name

    def render(self, scene: Scene, views: Views) -> np.ndarray:
        """One picture as (H, W, 3) uint8, row 0 at the top."""
        with self.ctx:
            self.renderer.draw(scene, views, self.width, self.height, self.fbo)
            raw = self.fbo.read(components=3, alignment=1)
        return np.frombuffer(raw, np.uint8).reshape(self.height, self.width, 3)[::-1].copy()

    def film_frames(
        self,
        film: Film,
        views: Views,
        scene: Scene | None = None,
        frames=None,
        progress: Callable[[int, int], None] | None = None,
        caption: bool = True,
    ) -> Iterator[np.ndarray]:
        """Pictures of the film's frames (1-based numbers, default all) one by one; forward
        kinematics of the whole film runs once, batched, before the first picture."""
        scene = scene or Scene(film.skeleton)
        if scene.film is not film:
            scene.set_film(film, 1)
        _ = scene.film_posed  # forward kinematics of the whole film in one batched pass
        numbers = list(range(1, len(film) + 1)) if frames is None else list(frames)
        total = len(numbers)
        for k, n in enumerate(numbers):
            scene.set_frame(n)
            if caption:
                scene.caption = f"frame {n} / {len(film)}" + (" key" if film.keys[n - 1] else "")
            yield self.render(scene, views)
            if progress:
                progress(k + 1, total)

    def draw_only(self, scene: Scene, views: Views) -> None:
        """Draw without reading back, waiting for the GL to finish (for timing)."""
        with self.ctx:
            self.renderer.draw(scene, views, self.width, self.height, self.fbo)
            self.ctx.finish()

    def release(self) -> None:
        with self.ctx:
            self.renderer.release()
            self.fbo.release()
            self._colour.release()
            self._depth.release()


def framed_views(
    scene: Scene, width: int, height: int, layout: str = "quad", perspective: bool = False, scale_percent: float = 100.0
) -> Views:
    """Views framed on the scene's figure (and film) at SCALE 100 %, then scaled."""
    views = Views(layout=layout, perspective=perspective)
    views.frame(scene.bounds_points(), width, height)
    views.set_scale(scale_percent)
    return views


def export(
    film: Film,
    path,
    width: int = 640,
    height: int = 480,
    layout: str = "quad",
    perspective: bool = False,
    scale_percent: float = 100.0,
    frame: int | None = None,
    onion: int | bool = False,
    path_joint: int | None = None,
    theme: str = "dark",
    progress: Callable[[int, int], None] | None = None,
    renderer: OffscreenRenderer | None = None,
    markers: bool = True,
    fill_views: bool = False,
    balance: bool = False,
    frames: tuple[int, int] | None = None,
    fps: float | None = None,
) -> int:
    """Render a film (or one frame of it, or ``frames`` first to last) to ``path``: .png, .gif,
    .mp4 or a folder of numbered PNGs (``balance``: with the centre of mass and the support
    polygon; ``fps``: the video's rate instead of the film's). The camera is framed once on
    the whole film, whichever frames are drawn, so the figure moves within a still picture and
    a frame is the same picture in any export of it (the window's playblast and ``aohm render``).
    Returns the number of pictures written; nothing is left on failure."""
    kind = raster_kind(path)
    width, height = check_size(width, height)
    if len(film) == 0:
        raise RenderError("the film has no frames to draw")
    views = Views(layout=layout, perspective=perspective)
    views.set_scale(scale_percent)  # checks the value before any work
    if frame is not None:
        film._index(frame)  # FrameNumberError with the film's range
    if frames is not None:
        first, last = (int(n) for n in frames)
        film._index(first)
        film._index(last)
        if last < first:
            raise RenderError(f"frames {first} to {last}: the first comes after the last")
    if fps is not None and not (np.isfinite(fps) and 0 < fps <= 1000):
        raise RenderError(f"the video's frame rate must be above 0 and at most 1000 fps, not {fps:g}")
    if frame is not None:
        numbers = [frame]
    elif frames is not None:
        numbers = list(range(first, last + 1))
    else:
        numbers = [1] if kind == "png" else list(range(1, len(film) + 1))
    if not numbers:
        raise RenderError("the film has no frames to draw")
    own = renderer is None
    renderer = renderer or OffscreenRenderer(width, height)
    try:
        return _export(
            film,
            path,
            renderer,
            views,
            numbers,
            width,
            height,
            scale_percent,
            onion,
            path_joint,
            theme,
            progress,
            markers,
            fill_views,
            balance,
            fps,
        )
    finally:
        if own:  # a renderer made for this export goes with it (the window exports again and again)
            renderer.release()


def _export(
    film,
    path,
    renderer,
    views,
    numbers,
    width,
    height,
    scale_percent,
    onion,
    path_joint,
    theme,
    progress,
    markers=True,
    fill_views=False,
    balance=False,
    fps=None,
) -> int:
    scene = Scene(film.skeleton, theme)
    scene.balance = balance
    # framed on frame 1's figure and every frame's joints, whichever frames are drawn
    scene.set_film(film, 1)
    # onion: how many frames each side of the drawn one (True means the default 3)
    scene.onion = bool(onion)
    if onion and onion is not True:
        scene.onion_before = scene.onion_after = int(onion)
    scene.path_joint = path_joint
    scene.markers = markers
    views.frame(scene.bounds_points(), width, height, shared=not fill_views)
    views.set_scale(scale_percent)
    scene.set_frame(numbers[0])
    fps = film.fps if fps is None else float(fps)
    if raster_kind(path) == "gif" and len(numbers) > 1:
        # a GIF plays at most 50 pictures a second: the frames it would skip are not drawn
        step = gif_step(fps)
        numbers, fps = numbers[::step], fps / step
    pictures = renderer.film_frames(film, views, scene, numbers, progress, caption=len(film) > 1)
    return write_raster(pictures, path, fps=fps)
