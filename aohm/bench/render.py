"""Drawing speed on this machine's OpenGL (Mesa llvmpipe here: software rendering).

- the four views of one frame at 1280×800 (the editor's redraw), waiting for the GL to finish:
  with a still camera (posing, playback: the background is copied in, not redrawn), while
  orbiting the ISOMETRIC view (its quarter of the background is redrawn), when every view's
  background is redrawn (SCALE, a resize, a new theme), and with onion skin (3 + 3 frames)
  stepping through the film (the ghosts are redrawn) or posing (they are kept);
- stepping one frame with onion skin on a 1000-frame film: the scene's update, no GL (the
  film's forward kinematics is cached; the peer is the old behaviour, which posed the whole
  film again on every step);
- off-screen frames read back to numpy arrays at 640×480;
- MP4 export of a 1000-frame film at 640×480, end to end (kinematics, drawing, encoding).
"""

from __future__ import annotations

import os
import tempfile
import time

import numpy as np

from aohm import FILMS_DIR
from aohm.bench import Result
from aohm.bench.timing import measure, measure_pair
from aohm.io.film import load_film
from aohm.model.film import Film
from aohm.render.offscreen import OffscreenRenderer, export, framed_views
from aohm.render.scene import Scene


def thousand_frames(film: Film, n: int = 1000) -> Film:
    """The demo film stretched to n frames by linear interpolation of its keys (joint angles
    and root), enough motion that every frame differs."""
    t = np.linspace(0, len(film) - 1, n)
    k = np.arange(len(film))
    angles = np.stack(
        [np.interp(t, k, film.angles[:, j, d]) for j in range(film.angles.shape[1]) for d in range(3)], axis=-1
    ).reshape(n, -1, 3)
    roots = np.stack([np.interp(t, k, film.roots[:, d]) for d in range(3)], axis=-1)
    keys = np.zeros(n, bool)
    keys[np.round(np.linspace(0, n - 1, len(film))).astype(int)] = True
    return Film(film.skeleton, roots, angles, keys, film.fps)


def run() -> list[Result]:
    demo = load_film(FILMS_DIR / "wave.film")
    big = OffscreenRenderer(1280, 800)
    name = big.renderer_name
    scene = Scene(demo.skeleton)
    scene.set_film(demo, 2)
    scene.selected = 10
    views = framed_views(scene, 1280, 800)

    def quad():
        big.draw_only(scene, views)

    quad()
    t_quad = measure(quad, repeat=15, number=5)

    def orbiting():  # the camera moves every picture, so the background is drawn afresh
        views.cameras["iso"].orbit(1.0, 0.0)
        big.draw_only(scene, views)

    t_orbit = measure(orbiting, repeat=15, number=5)

    flip = [100.0, 101.0]

    def rescaled():  # SCALE changes every view: the whole background is drawn afresh
        flip.reverse()
        views.set_scale(flip[0])
        big.draw_only(scene, views)

    t_whole = measure(rescaled, repeat=15, number=5)
    views.set_scale(100.0)
    scene.onion = True
    frames = [2, 3]

    def stepping():  # the next frame: new ghosts
        frames.reverse()
        scene.set_current(frames[0])
        big.draw_only(scene, views)

    t_onion_step = measure(stepping, repeat=15, number=5)
    poses = [demo.load_frame(2), demo.load_frame(2)]
    poses[1].angles[10, 0] += 20.0

    def posing():  # dragging a joint: the pose moves, the ghosts stay
        poses.reverse()
        scene.set_pose(poses[0])
        big.draw_only(scene, views)

    posing()
    t_onion_pose = measure(posing, repeat=15, number=5)
    scene.onion = False

    small = OffscreenRenderer(640, 480, ctx=big.ctx)
    film = thousand_frames(demo)
    t_step, t_step_old = _stepping(film)
    views_s = framed_views(Scene(film.skeleton), 640, 480)
    frames = small.film_frames(film, views_s, frames=range(1, 301))
    t0 = time.perf_counter()
    count = sum(1 for _ in frames)
    rate = count / (time.perf_counter() - t0)

    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "film.mp4")
        t0 = time.perf_counter()
        export(film, out, 640, 480, renderer=small)
        t_mp4 = time.perf_counter() - t0
    note = f"renderer: {name}"
    return [
        Result.timed(
            "render four views of one frame at 1280×800 (still camera)", t_quad, "ms", 1e3, target="≤ 5", note=note
        ),
        Result.timed(
            "render four views of one frame at 1280×800 (orbiting: the ISOMETRIC grid redrawn)",
            t_orbit,
            "ms",
            1e3,
            target="≤ 5",
        ),
        Result.timed(
            "render four views of one frame at 1280×800 (SCALE: every view's grid redrawn)", t_whole, "ms", 1e3
        ),
        Result.timed(
            "render four views at 1280×800, onion skin 3 + 3, stepping frames (ghosts redrawn)", t_onion_step, "ms", 1e3
        ),
        Result.timed("render four views at 1280×800, onion skin 3 + 3, posing (ghosts kept)", t_onion_pose, "ms", 1e3),
        Result.timed(
            "step one frame with onion skin on a 1000-frame film (scene update)",
            t_step,
            "ms",
            1e3,
            "re-posing the whole film each step",
            t_step_old,
        ),
        Result("off-screen frames to numpy at 640×480", rate, "frames/s", target="≥ 200", note=note),
        Result("MP4 export of a 1000-frame film at 640×480", t_mp4, "s", target="≤ 15", note=note),
    ]


def _stepping(film: Film):
    """Timings of a frame step with onion skin: the scene as the editor drives it now (the same
    film set again with the next frame), and with its film cache dropped every step."""
    scene = Scene(film.skeleton)
    scene.onion = True
    scene.set_film(film, 1)
    _ = scene.film_posed  # the motion path or framing the film left it cached
    frame = [1]

    def step():
        frame[0] = frame[0] % (len(film) - 1) + 1
        scene.set_film(film, frame[0])
        scene.figure_instances()

    def step_uncached():
        scene._film_token = None  # what every set_film did before the film token
        step()
        _ = scene.film_posed  # read for its cost: the cache is filled afresh

    # the old way in the same loop as the new, so their ratio is of runs on the same machine
    return measure_pair(step, step_uncached, repeat=7, number=20, peer_number=3)
