"""File → Export images/video, the playblast (under Xvfb): it offers view, size, frames and
fps, leaves the joint dots and onion skin out unless asked, and draws ``aohm render``'s own
pictures."""

from dataclasses import replace

import numpy as np
import pytest
from PIL import Image
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from aohm.cli import main
from aohm.io.raster import FRAME_PATTERN
from aohm.render.theme import DARK
from aohm.ui import playblast
from tests.ui.conftest import WAVE


@pytest.fixture
def window(open_window):
    w = open_window(film=WAVE)
    w.canvas.grab_image()
    if w.canvas.gl_error:
        pytest.skip(w.canvas.gl_error)
    # the animator's window as it is while posing: a joint selected (its rings), onion skin on
    w.session.select("RELBOW")
    w.actions["onion"].trigger()
    return w


def _joint_dots(img) -> int:
    """Pixels in the joint dots' colour (no other part of the dark theme's figure has it)."""
    joint = np.round(np.asarray(DARK.joint[:3]) * 255)
    return int((np.abs(img.astype(int) - joint).sum(-1) < 12).sum())


def test_a_playblast_frame_is_the_aohm_render_frame_pixel_for_pixel_and_has_no_joint_dots(
    window, monkeypatch, tmp_path
):
    out = tmp_path / "blast"
    monkeypatch.setattr(
        playblast,
        "ask",
        lambda w, path: replace(playblast.offered(w, str(out)), view="front", width=320, height=240, first=2, last=4),
    )
    window.actions["export_images"].trigger()
    assert "wrote 3 pictures (320×240, frames 2–4)" in window.message_bar.last_message[0]
    third = np.asarray(Image.open(out / FRAME_PATTERN.format(2)).convert("RGB"))  # frame 3, the second drawn
    rendered = tmp_path / "render.png"
    assert (
        main(
            [
                "render",
                str(WAVE),
                "--frame",
                "3",
                "--view",
                "front",
                "--size",
                "320x240",
                "-o",
                str(rendered),
                "--quiet",
            ]
        )
        == 0
    )
    assert np.array_equal(third, np.asarray(Image.open(rendered).convert("RGB")))
    assert _joint_dots(third) == 0
    # the dots when asked for: the same test finds them
    dotted = tmp_path / "dots.png"
    monkeypatch.setattr(
        playblast,
        "ask",
        lambda w, path: replace(
            playblast.offered(w, str(dotted)), view="front", width=320, height=240, first=3, last=3, markers=True
        ),
    )
    window.actions["export_images"].trigger()
    assert _joint_dots(np.asarray(Image.open(dotted).convert("RGB"))) > 20


def test_the_dialog_offers_the_windows_view_the_films_frames_and_fps_with_dots_and_onion_off(
    window, monkeypatch, tmp_path
):
    window.actions["view_side"].trigger()
    out = tmp_path / "side.gif"
    seen = {}

    def answer():
        dlg = next(
            d for d in QApplication.topLevelWidgets() if isinstance(d, playblast.PlayblastDialog) and d.isVisible()
        )
        seen.update(
            view=dlg.view_box.currentData(),
            frames=(dlg.first_box.value(), dlg.last_box.value()),
            fps=dlg.fps_box.value(),
            dots=dlg.markers_box.isChecked(),
            onion=dlg.onion_box.isChecked(),
            size=(dlg.width_box.value(), dlg.height_box.value()),
        )
        dlg.path_edit.setText(str(out))
        dlg.width_box.setValue(200)
        dlg.height_box.setValue(150)
        dlg.fps_box.setValue(10.0)
        dlg.accept()

    QTimer.singleShot(200, answer)
    window.actions["export_images"].trigger()
    film = window.session.film
    assert seen == {
        "view": "side",
        "frames": (1, len(film)),
        "fps": pytest.approx(film.fps),
        "dots": False,
        "onion": False,
        "size": (640, 480),
    }
    assert out.exists()
    gif = Image.open(out)
    assert gif.size == (200, 150) and gif.n_frames == len(film)
    assert gif.info["duration"] == pytest.approx(100, abs=10)  # 10 fps


def test_a_range_the_film_lacks_is_a_message_and_writes_nothing(window, monkeypatch, tmp_path):
    out = tmp_path / "bad.mp4"
    monkeypatch.setattr(
        playblast, "ask", lambda w, path: replace(playblast.offered(w, str(out)), first=1, last=len(w.session.film) + 5)
    )
    window.actions["export_images"].trigger()
    text, level = window.message_bar.last_message
    assert level == "error" and "frame" in text
    assert not out.exists()
