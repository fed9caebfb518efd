"""``aohm gui --demo NAME``: a shipped example film opens by name, as a new film."""

import subprocess
import sys

from aohm import demo_film


def test_a_demo_opens_as_a_new_film_that_save_does_not_write_back(qtbot):
    from aohm.ui.app import make_window

    window = make_window(demo_film("wave"), demo=True)
    qtbot.addWidget(window, before_close_func=lambda w: w.session.mark_saved())
    session = window.session
    assert len(session.film) == 5 and session.name == "wave.film"
    assert session.path is None  # SAVE-FILM asks where: the installation is never written


def test_gui_demo_takes_a_screenshot_from_any_folder(tmp_path):
    out = tmp_path / "s.png"
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "aohm",
            "gui",
            "--demo",
            "wave",
            "--screenshot",
            str(out),
            "--quit-after",
            "300",
            "--size",
            "800x500",
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    from PySide6.QtGui import QImage

    img = QImage(str(out))
    assert (img.width(), img.height()) == (800, 500)


def test_the_demo_capture_opens_as_a_new_film_of_its_own_figure(qtbot):
    from aohm.io.bvh import load_bvh
    from aohm.ui.app import make_window

    path = demo_film("capture")
    window = make_window(path, demo=True)
    qtbot.addWidget(window, before_close_func=lambda w: w.session.mark_saved())
    session, capture = window.session, load_bvh(path)
    assert len(session.film) == len(capture) == 455
    assert session.film.skeleton.names == capture.skeleton.names and "RightWrist" in capture.skeleton.names
    assert session.path is None  # a copy to edit: the installation is never written
