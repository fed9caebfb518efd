"""``aohm bench ui``: the editor's latency as an animator feels it, in the real window.

The window is driven in-process by QTest mouse and key events (under Xvfb on a machine without
a screen), and every figure runs from the event to the frame on screen: the canvas's picture
drawn and the window flushed (the event-loop pass that painted it returned), measured for each
event on its own (the next one is sent after the picture of the last):

- a joint drag: the right wrist dragged in the FRONT view along an arc that leaves the arm's
  reach for part of the way (the best-effort path) and comes back;
- a rotate ring: RELBOW's flexion ring dragged in the SIDE view, to and fro along the ring
  (the elbow bends and straightens inside its limits);
- a slider step: RELBOW θ's slider moved by the arrow key;
- a frame step: PgDown on a 10 000-frame film;
- playback of a 10 000-frame capture at 60 and 120 fps: distinct frames painted per second of
  film time (the target is the film's fps);
- the timeline of a 5 000-key film repainted from scratch;
- the curve editor with 6 channels of a 10 000-frame film, and the dope sheet of a 55-joint
  capture with a key on every frame (69 frames, and repeated to 10 000), repainted from scratch
  (their pictures drawn again, as after an edit);
- start-up: a new process until the first painted window on the demo film.

``short`` (``AOHM_BENCH_SHORT=1``) runs a few events of each, for CI: the numbers are then
not figures to quote, only proof the harness works.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import time

import numpy as np
from PySide6.QtCore import QEventLoop, QPoint, Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication

from aohm import FILMS_DIR
from aohm.bench import Result
from aohm.bench.bvh import BVH_DIR
from aohm.bench.live import live_film
from aohm.bench.render import thousand_frames
from aohm.bench.timing import Timing
from aohm.editor import commands as C
from aohm.editor.session import Session
from aohm.io.bvh import load_bvh
from aohm.io.film import load_film
from aohm.ui.main_window import MainWindow

WINDOW = (1400, 900)


def _pct(xs, q) -> float:
    return float(np.percentile(np.asarray(xs, float), q)) if len(xs) else math.nan


#: Events sent first and not counted: the first pictures after a window opens fill its caches
#: (the figure's boxes, the timeline's strip), which no later event pays again.
WARM_UP = 5
#: Playback and start-up are run this many times after a warm-up run; the best and the median
#: run are printed, so a burst of load elsewhere shows as spread, not as the figure.
RUNS = 3


def _latency_results(name: str, ms: list[float], target: str, warm_up: int = WARM_UP) -> list[Result]:
    """The median and the p90 (judged) of the events after the warm-up, with the fastest event
    and the spread (p90 over the median) beside them."""
    ms = ms[warm_up:] if len(ms) > warm_up else ms
    med, p90 = _pct(ms, 50), _pct(ms, 90)
    spread = f"{(p90 / med - 1) * 100:.0f} %" if med > 0 else "n/a"
    note = (
        f"{len(ms)} events after {warm_up} not counted; fastest {min(ms, default=math.nan):.3g} ms, "
        f"median {med:.3g}, p90 {p90:.3g} (spread {spread})"
    )
    return [
        Result(f"ui {name} median", med, "ms", note=note),
        Result(f"ui {name} p90", p90, "ms", target=target, note=note),
    ]


def _playback_result(app, name: str, fps: float, seconds: float, runs: int, film=None) -> Result:
    """Frames shown per second of ``runs`` playbacks after a shorter warm-up one: the best run
    is the figure the target judges (as the fastest of a timing), the median run beside it."""
    make = (lambda: None) if film is None else (lambda: film.copy())
    playback_counts(app, fps, min(seconds, 0.5), make())
    got = [playback_counts(app, fps, seconds, make()) for _ in range(runs)]
    rates = [g[0] for g in got]
    best = max(range(runs), key=lambda i: rates[i])
    shown, due = got[best][1], got[best][2]
    med = float(np.median(rates))
    spread = f"{(1 - med / rates[best]) * 100:.0f} %" if rates[best] > 0 else "n/a"
    return Result(
        name,
        rates[best],
        "frames shown/s",
        target=f"≥ {fps:g}",
        note=f"best of {runs} runs of {seconds:g} s: {shown} of the {due} frames due painted; "
        f"median run {med:.4g} (spread {spread})",
    )


class PaintClock:
    """Counts the canvas's pictures; ``wait`` runs the event loop until one more is painted."""

    def __init__(self, app, canvas):
        self.app, self.canvas = app, canvas
        self.painted_at = None
        canvas.after_paint = self._painted

    def _painted(self, canvas) -> None:
        ctx = getattr(canvas, "_ctx", None)
        if ctx is not None and hasattr(canvas, "defaultFramebufferObject"):
            ctx.finish()  # an OpenGL-widget canvas: the picture is really drawn, not just queued
        self.painted_at = time.perf_counter()

    def wait(self, before: int, timeout: float = 3.0) -> float | None:
        """Time the window was on screen after the first picture after count ``before``: the
        event-loop pass that painted it has also flushed (composed) the window. None: nothing
        was painted."""
        end = time.perf_counter() + timeout
        while self.canvas.paint_count == before:
            if time.perf_counter() > end:
                return None
            self.app.processEvents(QEventLoop.AllEvents, 5)
        return time.perf_counter()

    def idle(self, seconds: float = 0.02) -> None:
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            self.app.processEvents()

    def measure(self, send) -> float | None:
        """Milliseconds from ``send()`` (which posts or sends an event) to the next picture."""
        self.idle(0.005)
        before = self.canvas.paint_count
        t0 = time.perf_counter()
        send()
        t1 = self.wait(before)
        return None if t1 is None else (t1 - t0) * 1000.0


def long_film(frames: int = 10_000, fps: float = 120.0):
    """A capture-like film: the demo film stretched to ``frames`` frames, every frame a key
    (as an imported capture's are)."""
    film = thousand_frames(load_film(FILMS_DIR / "wave.film"), frames)
    film.keys[:] = True
    film.fps = fps
    return film


def _window(app, film=None):
    w = MainWindow(Session())
    w.resize(*WINDOW)
    w.show()
    if film is not None:
        w.push(lambda: C.ReplaceFilm(w.session, film, "bench film"), quiet=True)
        w.undo_stack.clear()
    clock = PaintClock(app, w.canvas)
    clock.wait(-1)
    clock.idle(0.3)
    return w, clock


def _close(w) -> None:
    w.session.mark_saved()
    w.timeline.set_playing(False)
    w.close()
    w.deleteLater()


def drag_path(w, steps: int):
    """Pixel positions of a right-wrist drag in the FRONT view, in the plane through the wrist:
    out to the side and up (the elbow bends: reachable), over the head, across the body to
    the figure's left (blocked by the shoulder's limits: the best-effort path the profile
    found slow) and out beyond the arm's length (too far), a quarter of the steps each."""
    c = w.canvas
    wd, ht = c._device_size()
    vp = dict(c.views.viewports(wd, ht))["front"]
    cam = c.views.cameras["front"]
    sk = w.session.skeleton
    pos = w.session.posed().positions
    sh, wr = pos[sk.joint_index("RSHOULDER")], pos[sk.joint_index("RWRIST")]
    arm = float(np.linalg.norm(wr - sh))
    side = np.sign(wr[0] - pos[0][0]) or -1.0  # the right side's x sign
    corners = [
        wr,
        sh + [side * 0.6 * arm, -0.3 * arm, 0.0],  # out and up: the elbow bends
        sh + [0.0, 0.8 * arm, 0.0],  # over the head
        sh + [-side * 1.2 * arm, -0.4 * arm, 0.0],  # across the body: limits block
        sh + [side * 1.5 * arm, -0.2 * arm, 0.0],
    ]  # beyond the arm's length
    legs = np.array_split(np.arange(steps), len(corners) - 1)
    world = []
    for (a, b), leg in zip(zip(corners[:-1], corners[1:]), legs):
        for t in np.linspace(0, 1, len(leg) + 1)[1:]:
            world.append(a + t * (b - a))
    px = cam.project(np.array(world), vp)[:, :2]
    start = cam.project(wr[None], vp)[0, :2]
    return start, px


def bench_drag(app, steps: int, film=None, frame: int | None = None) -> list[float]:
    """Event → painted frame of each step of a right-wrist drag (``film`` at ``frame``: a key
    of a live film, whose inbetweens follow on release)."""
    w, clock = _window(app, film)
    if frame is not None:
        w.session.go_to(frame)
        clock.idle(0.2)
    try:
        start, pts = drag_path(w, steps)
        return _timed_drag(clock, w.canvas, (int(start[0]), int(start[1])), pts)
    finally:
        _close(w)


def ring_path(w, joint: str, dof: int, view: str, steps: int):
    """The press pixel on ``joint``'s ring of ``dof`` (where the view shows it widest) and the
    pixels of a drag to and fro along its tangent there, ±70 pixels."""
    from aohm.render import handles as H

    c = w.canvas
    s = w.session
    s.select(s.skeleton.joint_index(joint))
    c.grab_image()  # the handles are placed
    h = next(x for x in c.handles if x.kind == "ring" and x.index == dof)
    wd, ht = c._device_size()
    vp = dict(c.views.viewports(wd, ht))[view]
    proj = c._projector(view, vp)
    pts = H.ring_points(h)
    px = proj(pts)
    k = int(np.argmax(np.hypot(*(px - proj(h.centre)).T)))
    a, b = proj(np.stack([pts[k], pts[k] + 1e-3 * np.cross(h.axis, pts[k] - h.centre)]))
    t = (b - a) / np.linalg.norm(b - a)
    if H.ring_turn(h, proj, pts[k], 10 * t) < 0:
        t = -t  # the first way bends the joint (it starts straight)
    phase = np.arange(1, steps + 1) / 40.0
    along = 70.0 * (1.0 - np.abs((phase % 2.0) - 1.0))  # 0 → 70 → 0 pixels, and again
    return px[k], px[k] + along[:, None] * t


def bench_ring_drag(app, steps: int) -> list[float]:
    """Event → painted frame of each step of a drag of RELBOW's flexion ring in SIDE."""
    w, clock = _window(app)
    try:
        start, pts = ring_path(w, "RELBOW", 0, "side", steps)
        clock.idle(0.1)
        return _timed_drag(clock, w.canvas, (int(round(start[0])), int(round(start[1]))), pts)
    finally:
        _close(w)


def _timed_drag(clock, canvas, start, pts) -> list[float]:
    """Press at ``start`` (pixels), move through ``pts`` timing each move from its event to its
    painted frame (ms), release at the last point: the drags of the joint and of a ring."""
    QTest.mousePress(canvas, Qt.LeftButton, Qt.NoModifier, QPoint(*start))
    clock.idle(0.02)
    ms = []
    for x, y in pts:
        got = clock.measure(lambda: QTest.mouseMove(canvas, QPoint(int(round(x)), int(round(y)))))
        if got is not None:
            ms.append(got)
    x, y = pts[-1]
    QTest.mouseRelease(canvas, Qt.LeftButton, Qt.NoModifier, QPoint(int(round(x)), int(round(y))))
    clock.idle(0.05)
    return ms


def bench_slider(app, steps: int) -> list[float]:
    w, clock = _window(app)
    try:
        editor = w.panel.joint_editor
        editor.joint_box.setCurrentIndex(w.session.skeleton.joint_index("RELBOW"))
        slider = editor.sliders[0]
        slider.setFocus()
        clock.idle(0.05)
        ms = []
        for i in range(steps):
            key = Qt.Key_Right if (i // 20) % 2 == 0 else Qt.Key_Left
            got = clock.measure(lambda: QTest.keyClick(slider, key))
            if got is not None:
                ms.append(got)
        return ms
    finally:
        _close(w)


def bench_layer_weight(app, steps: int) -> list[float]:
    """Event → painted of each step of a drag of a layer's weight slider (the Layers panel): an
    additive layer over 1 000 frames of the 10 000-frame capture, the frame on show
    inside it; the slider held down, its value moved 7 steps (0.007) at a time."""
    from aohm.editor.layer_commands import AddLayer
    from aohm.interp.layers import layer_of_edit

    film = long_film()
    w, clock = _window(app, film)
    try:
        s = w.session
        before = s.film.load_frame(5000)
        after = before.copy()
        for name, d in (("RSHOULDER", 30.0), ("LSHOULDER", -25.0), ("RELBOW", 15.0)):
            after.angles[s.skeleton.joint_index(name), 0] += d
        w.push(lambda: AddLayer(s, layer_of_edit(s.film, "bench", before, after, 5000, 4531, 5470, 30)), quiet=True)
        s.go_to(5000)
        w.actions["layers"].trigger()
        slider = w.layers_panel.slider
        clock.idle(0.1)
        ms = []
        slider.setSliderDown(True)  # one drag: its steps merge into one undo step
        value = slider.value()
        for i in range(steps):
            value += -7 if (i // 20) % 2 == 0 else 7
            got = clock.measure(lambda v=value: slider.setValue(v))
            if got is not None:
                ms.append(got)
        slider.setSliderDown(False)
        return ms
    finally:
        _close(w)


def bench_pinned_pelvis_drag(app, steps: int) -> list[float]:
    """Event → painted of each step of a drag of the pelvis (the root) in the FRONT view at a key
    of a 10 000-frame standing film whose two ankles are pinned over frames 4001–5000: down and
    from side to side, the pinned legs solved again at every step (``aohm.interp.pins``)."""
    from aohm.bench.live import forward_place
    from aohm.interp import live
    from aohm.interp.pins import set_pins
    from aohm.model.film import Film
    from aohm.model.pins import make
    from aohm.model.pose import Pose

    from aohm.io.figure import default_skeleton

    sk = default_skeleton()
    pose = Pose.initial(sk)
    n = 10_000
    film = Film(sk, np.repeat(pose.root[None], n, 0), np.repeat(pose.angles[None], n, 0), np.arange(n) % 10 == 0)
    film.baked[:] = False
    live.evaluate(film)
    set_pins(film, [make(sk, n, j, 4001, 5000, forward_place(film, j, 4000)) for j in ("LANKLE", "RANKLE")])
    live.settle(film)
    w, clock = _window(app, film)
    try:
        w.session.go_to(4501)
        clock.idle(0.2)
        c = w.canvas
        wd, ht = c._device_size()
        vp = dict(c.views.viewports(wd, ht))["front"]
        cam = c.views.cameras["front"]
        root = w.session.posed().positions[0]
        t = np.linspace(0.0, 1.0, steps)
        world = root + np.stack([8.0 * np.sin(4 * np.pi * t), -15.0 * t, 0.0 * t], axis=1)
        px = cam.project(world, vp)[:, :2]
        start = cam.project(root[None], vp)[0, :2]
        QTest.mousePress(c, Qt.LeftButton, Qt.NoModifier, QPoint(int(start[0]), int(start[1])))
        clock.idle(0.02)
        ms = []
        for x, y in px:
            got = clock.measure(lambda x=x, y=y: QTest.mouseMove(c, QPoint(int(round(x)), int(round(y)))))
            if got is not None:
                ms.append(got)
        x, y = px[-1]
        QTest.mouseRelease(c, Qt.LeftButton, Qt.NoModifier, QPoint(int(round(x)), int(round(y))))
        clock.idle(0.05)
        return ms
    finally:
        _close(w)


def bench_frame_step(app, steps: int) -> list[float]:
    w, clock = _window(app, long_film())
    try:
        w.canvas.setFocus()
        w.activateWindow()
        clock.idle(0.05)
        ms = []
        win = w.windowHandle()  # through the window system, so the PgDown shortcut is matched
        for _ in range(steps):
            got = clock.measure(lambda: QTest.keyClick(win, Qt.Key_PageDown))
            if got is not None:
                ms.append(got)
        return ms
    finally:
        _close(w)


def bench_playback(app, fps: float, seconds: float) -> float:
    """Distinct frames painted per second of film time while playing."""
    return playback_counts(app, fps, seconds)[0]


def playback_counts(app, fps: float, seconds: float, film=None) -> tuple[float, int, int]:
    """(frames painted per second of film time, frames painted of those due, frames due).

    The frames due are those after the first that fell due, by the timeline's own clock, at
    least one frame period before the run stopped: each had its whole period to be painted
    (the frame falling due in the run's last period is not yet late, and counting it would cap
    a player that paints every frame at fps − 1/seconds). The figure is fps × the fraction of
    them painted: the film's fps when every frame due was shown, less for every frame dropped,
    and less for a player that runs slow (its frames fall due by the clock and are missed)."""
    if film is None:
        film = long_film(fps=fps)
    film.fps = fps
    w, clock = _window(app, film)
    try:
        shown = set()
        c, s = w.canvas, w.session

        def painted(canvas):
            clock._painted(canvas)
            shown.add(s.current)

        c.after_paint = painted
        w.actions["animate"].trigger()
        first = s.current
        t0 = time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            app.processEvents()
        w.actions["animate"].trigger()
        elapsed = w.timeline.clock.seconds
        due = max(int(elapsed * fps) - 1, 1)
        painted_due = len(shown & set(range(first + 1, first + due + 1)))
        return fps * painted_due / due, painted_due, due
    finally:
        _close(w)


def bench_timeline(app, repeat: int) -> list[float]:
    """Milliseconds to repaint the timeline of a 5 000-key film from scratch (its marks redrawn,
    as after an edit or a zoom)."""
    w, clock = _window(app, long_film(5000))
    try:
        strip = w.timeline.strip
        ms = []
        for _ in range(repeat):
            strip._strip = None
            t0 = time.perf_counter()
            strip.repaint()
            ms.append((time.perf_counter() - t0) * 1000.0)
        return ms
    finally:
        _close(w)


def _repaints(widget, repeat: int) -> list[float]:
    """Milliseconds to repaint a dock's widget from scratch (its kept picture dropped)."""
    ms = []
    for _ in range(repeat):
        widget.invalidate(values=True)
        t0 = time.perf_counter()
        widget.repaint()
        ms.append((time.perf_counter() - t0) * 1000.0)
    return ms


def bench_curve_editor(app, repeat: int) -> list[float]:
    """The curve editor of a 10 000-frame film (a key every frame) showing 6 channels: the
    right shoulder's θ φ ψ and the body's x y z, every frame in view."""
    from aohm.ui.curve_channels import ChannelId, joint_channels

    w, clock = _window(app, long_film(10_000))
    try:
        dock = w.curve_dock
        dock.show()
        dock.raise_()
        sk = w.session.skeleton
        dock.view.set_channels([*joint_channels(sk, sk.index["RSHOULDER"]), *(ChannelId(None, k) for k in range(3))])
        dock.view.fit_all()
        clock.idle(0.2)
        return _repaints(dock.view, repeat)
    finally:
        _close(w)


def bench_dope_sheet(app, repeat: int, frames: int | None = None) -> list[float]:
    """The dope sheet of the 55-joint capture, every frame a key (``frames``: repeated to that
    many), every frame in view."""
    from aohm.model.film import Film

    cap = load_bvh(BVH_DIR / "mixamo_55joints.bvh")
    if frames is not None:
        cap = cap.take(np.arange(frames) % len(cap))
    cap = Film(cap.skeleton, cap.roots, cap.angles, np.ones(len(cap), bool), fps=cap.fps, shifts=cap.shifts)
    w, clock = _window(app, cap)
    try:
        dock = w.dope_dock
        dock.show()
        dock.raise_()
        dock.sheet.fit_all()
        clock.idle(0.2)
        return _repaints(dock.sheet, repeat)
    finally:
        _close(w)


STARTUP_CHILD = f"""
import os, sys, time
t0 = float(sys.argv[1])
from PySide6.QtWidgets import QApplication
from aohm.ui.app import make_window
app = QApplication(sys.argv[:1])
w = make_window(sys.argv[2])
w.resize({WINDOW[0]}, {WINDOW[1]})
state = {{}}
def painted(canvas):
    if 'done' not in state:
        state['done'] = time.time()
        print(state['done'] - t0, flush=True)
        os._exit(0)  # measured: nothing to tidy up
w.canvas.after_paint = painted
w.show()
app.exec()
"""


def bench_startup(repeat: int) -> list[float]:
    """Seconds from starting a new Python process to the first painted window (demo film)."""
    film = str(FILMS_DIR / "wave.film")
    out = []
    for _ in range(repeat):
        t0 = time.time()
        r = subprocess.run(
            [sys.executable, "-c", STARTUP_CHILD, repr(t0), film],
            capture_output=True,
            text=True,
            timeout=60,
            env=os.environ.copy(),
        )
        lines = r.stdout.strip().splitlines()
        if r.returncode == 0 and lines:
            out.append(float(lines[-1]))
    return out


def _have_display() -> bool:
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or os.environ.get("QT_QPA_PLATFORM"))


def run(short: bool | None = None) -> list[Result]:
    if short is None:
        short = os.environ.get("AOHM_BENCH_SHORT", "") not in ("", "0")
    if not _have_display():
        return [
            Result(
                "ui",
                math.nan,
                "ms",
                note="skipped: no display; run under xvfb-run (xvfb-run -s '-screen 0 1400x900x24' aohm bench ui)",
            )
        ]

    app = QApplication.instance() or QApplication(sys.argv[:1])
    warm = 1 if short else WARM_UP
    n = (6 if short else 60) + warm  # the events counted, after the warm-up ones
    runs, seconds = (1, 0.5) if short else (RUNS, 2.0)
    results = []
    results += _latency_results("joint drag", bench_drag(app, n), "≤ 16 ms", warm)
    big = live_film()  # the live bench's film: 10 000 frames, a key every 10
    results += _latency_results(
        "joint drag on a key of a live 10 000-frame film",
        bench_drag(app, n, big, big.key_numbers[len(big.key_numbers) // 2]),
        "≤ 16 ms",
        warm,
    )
    results += _latency_results("dragging a rotate ring: event → painted", bench_ring_drag(app, n), "≤ 16 ms", warm)
    results += _latency_results("slider step", bench_slider(app, n), "≤ 16 ms", warm)
    results += _latency_results("frame step", bench_frame_step(app, n), "≤ 16 ms", warm)
    results += _latency_results("layer weight step, 1000 of 10000 frames", bench_layer_weight(app, n), "≤ 16 ms", warm)
    results += _latency_results("timeline repaint, 5000 keys", bench_timeline(app, n), "≤ 20 ms", warm)
    results += _latency_results(
        "curve editor repaint, 6 channels × 10000 frames", bench_curve_editor(app, n), "≤ 16 ms", warm
    )
    capture = BVH_DIR / "mixamo_55joints.bvh"
    if capture.is_file():
        results += _latency_results(
            "dope sheet repaint, 55-joint capture, a key every frame", bench_dope_sheet(app, n), "≤ 16 ms", warm
        )
        results += _latency_results(
            "dope sheet repaint, 55 joints × 10000 frames, a key every frame",
            bench_dope_sheet(app, n, 10_000),
            "≤ 16 ms",
            warm,
        )
    for fps in (60.0, 120.0):
        results.append(_playback_result(app, f"ui playback 10000 frames at {fps:g} fps", fps, seconds, runs))
    capture = BVH_DIR / "mixamo_55joints.bvh"
    if capture.is_file():  # a 55-joint capture played from its frames (every frame a key),
        cap = load_bvh(capture)  # repeated to outlast the run (its 69 frames end in 0.6 s)
        results.append(
            _playback_result(
                app,
                "ui playback of a 55-joint capture at 120 fps",
                120.0,
                seconds,
                runs,
                cap.take(np.arange(1200) % len(cap)),
            )
        )
    # (after the playback figures: its 10 000-frame film with pins is the heaviest window here)
    results += _latency_results(
        "pelvis drag, both feet pinned, 10000 frames", bench_pinned_pelvis_drag(app, n), "≤ 16 ms", warm
    )
    # the first start reads every file from disk: a warm-up, then the fastest and median starts
    starts = bench_startup(1 + (1 if short else 5))[1:]
    if starts:
        results.append(
            Result.timed(
                "ui start-up to the first painted window",
                Timing(float(np.min(starts)), float(np.median(starts))),
                "s",
                target="≤ 1.5 s",
                note=f"{len(starts)} starts after a warm-up one",
            )
        )
    else:
        results.append(
            Result("ui start-up to the first painted window", math.nan, "s", note="skipped: the window did not start")
        )
    return results
