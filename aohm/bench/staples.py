"""``aohm bench staples``: the staples' figures — the reach envelope of one limb (computed afresh,
not from the cache), its drawing per view, and the curve view's repaint on a 10 000-frame film.

The drawing is timed off screen (EGL) in the multi-view at 1400×900, with and without the
envelope: the difference over the four views is the cost per view. The curve view is timed in
a real widget (under Xvfb, or Qt's offscreen platform without a display) at 1300×320 with six
lanes: a repaint after an edit draws the curves afresh; a repaint while playing draws the kept
picture and the frame line.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np

from aohm import DATA_DIR
from aohm.bench import Result
from aohm.bench.timing import measure
from aohm.editor.session import Session
from aohm.io.figure import default_skeleton
from aohm.io.film import load_film
from aohm.kinematics.envelope import compute_envelope, envelope_limb, envelope_of
from aohm.model.film import Film
from aohm.model.pose import Pose, random_in_limit_states
from aohm.render.offscreen import OffscreenRenderer, framed_views
from aohm.render.scene import Scene


def _envelope() -> list[Result]:
    sk = default_skeleton()
    out = []
    for joint in ("RWRIST", "LANKLE"):
        limb = envelope_limb(sk, joint)
        t = measure(lambda: compute_envelope(joint, limb), repeat=3)
        env = envelope_of(sk, joint)
        out.append(
            Result.timed(
                f"envelope {joint}",
                t,
                "ms",
                1000,
                target="≤ 1 s",
                note=f"{env.volume / 1000:.1f} litres, {len(env.shell)} shell points",
            )
        )
    pose = Pose.initial(sk)
    pose.angles[sk.index["RELBOW"], 0] = 60.0
    env = envelope_of(sk, "RWRIST")
    out.append(Result.timed("envelope RWRIST margin", measure(lambda: env.margin(sk, pose), repeat=3), "ms", 1000))
    return out


def _drawing() -> list[Result]:
    try:
        film = load_film(DATA_DIR.parent / "films" / "wave.film")
        scene = Scene(film.skeleton)
        scene.set_film(film, 2)
        r = OffscreenRenderer(1400, 900)
    except Exception as e:  # no EGL here: say so, do not fail the other figures
        return [Result("envelope drawing per view", math.nan, "ms", note=f"skipped: {e}")]
    views = framed_views(scene, 1400, 900)
    out = []
    try:

        def draw():
            r.draw_only(scene, views)

        # differences of the fastest runs: the least disturbed draws with and without the shells
        base = measure(draw, repeat=25).min
        scene.envelopes = {"RWRIST"}
        draw()  # the shell uploaded once
        one = measure(draw, repeat=25).min
        scene.envelopes = {"RWRIST", "LWRIST", "RANKLE", "LANKLE"}
        draw()
        four = measure(draw, repeat=25).min
        out.append(
            Result(
                "envelope drawing per view (one limb)",
                max(one - base, 0.0) / 4 * 1000,
                "ms",
                target="≤ 2 ms",
                note=f"multi-view draw {base * 1000:.2f} → {one * 1000:.2f} ms",
            )
        )
        out.append(
            Result(
                "envelope drawing per view (four limbs)",
                max(four - base, 0.0) / 4 * 1000,
                "ms",
                note=f"multi-view draw {four * 1000:.2f} ms",
            )
        )
    finally:
        r.release()
    return out


def _curve_view() -> list[Result]:
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    # deferred: Qt (PySide6, and the curve view built on it) is loaded for this figure alone;
    # the envelope and EGL drawing figures above run without it
    from PySide6.QtWidgets import QApplication

    from aohm.ui.curve_channels import ChannelId, joint_channels
    from aohm.ui.curve_view import CurveEditor

    app = QApplication.instance() or QApplication(sys.argv[:1])

    sk = default_skeleton()
    n = 10_000
    rng = np.random.default_rng(1)
    keys = random_in_limit_states(sk, n // 25 + 1, rng)
    t = np.linspace(0, len(keys) - 1, n)
    angles = np.stack(
        [np.stack([np.interp(t, np.arange(len(keys)), keys[:, j, k]) for k in range(3)], -1) for j in range(len(sk))], 1
    )
    film = Film(sk, np.tile([0.0, 100.0, 0.0], (n, 1)) + rng.normal(0, 0.5, (n, 3)), angles, np.arange(n) % 25 == 0)
    session = Session(film)
    session.select(sk.index["RSHOULDER"])
    view = CurveEditor(session, push=lambda make, quiet=False: make().do())
    view.set_channels([*joint_channels(sk, sk.index["RSHOULDER"]), *(ChannelId(None, k) for k in range(3))])
    view.resize(1300, 320)
    view.show()
    app.processEvents()

    def edited():
        view._picture_key = None
        view.repaint()

    def playing():
        session.current = session.current % n + 1
        view.repaint()

    full = measure(edited, repeat=15)
    step = measure(playing, repeat=30)
    view.close()
    return [
        Result.timed(
            "curve view repaint, 10 000 frames (after an edit)",
            full,
            "ms",
            1000,
            target="≤ 16 ms",
            note="6 channels, 1300×320",
        ),
        Result.timed("curve view repaint, 10 000 frames (playing)", step, "ms", 1000, target="≤ 16 ms"),
    ]


def run() -> list[Result]:
    return [*_envelope(), *_drawing(), *_curve_view()]
