"""Small things an animator notices: no '*' right after opening, Save As proposes a name, a
drag's unreachable goal keeps its message after release and its undo label names the reached
point, singular counts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402

from aohm import DATA_DIR  # noqa: E402
from aohm.editor.session import count_of  # noqa: E402
from aohm.ui import dialogs  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def window(open_window):
    return open_window(size=(1400, 900))


def a_bvh(tmp_path) -> Path:
    from aohm.io.film import load_film
    from aohm.io.registry import save_any

    out = tmp_path / "walk.bvh"
    save_any(load_film(ROOT / "films" / "walk.film"), out)
    return out


def test_a_freshly_opened_figure_file_film_or_capture_shows_no_star(window, tmp_path):
    for path in (DATA_DIR / "joint.file", ROOT / "films" / "wave.film", a_bvh(tmp_path)):
        assert window.open_path(path)
        assert not window.session.modified, path
        assert "*" not in window.windowTitle() and "*" not in window.message_bar.film_label.text()


def test_save_as_proposes_the_films_name_beside_what_was_opened(window, tmp_path, monkeypatch):
    asked = []
    monkeypatch.setattr(
        dialogs.QFileDialog,
        "getSaveFileName",
        staticmethod(lambda parent, title, directory, filt: asked.append(directory) or ("", "")),
    )
    bvh = a_bvh(tmp_path)
    assert window.open_path(bvh)
    window.files.save_film_as()
    assert Path(asked[-1]) == tmp_path.resolve() / "walk.film"
    window.files.export_bvh()
    assert Path(asked[-1]) == tmp_path.resolve() / "walk.bvh"
    monkeypatch.setattr(dialogs, "ask_figure", lambda parent, this: "this")  # INIT-FILM after a capture asks
    window.actions["init_film"].trigger()
    window.files.save_film_as()
    assert Path(asked[-1]).name == "untitled.film"


def drag(window, qtbot, goals):
    """Drag the right wrist through world goals in the FRONT view (QTest mouse events)."""
    c = window.canvas
    w, h = c._device_size()
    vp = dict(c.views.viewports(w, h))["front"]
    cam = c.views.cameras["front"]
    j = window.session.skeleton.joint_index("RWRIST")
    start = cam.project(window.session.posed().positions[j][None], vp)[0]
    QTest.mousePress(c, Qt.LeftButton, Qt.NoModifier, QPoint(int(start[0]), int(start[1])))
    px = cam.project(np.asarray(goals, float), vp)
    for x, y, *_ in px:
        QTest.mouseMove(c, QPoint(int(round(x)), int(round(y))))
        qtbot.wait(5)
    QTest.mouseRelease(c, Qt.LeftButton, Qt.NoModifier, QPoint(int(round(px[-1, 0])), int(round(px[-1, 1]))))
    qtbot.wait(5)


def test_an_unreachable_drag_keeps_its_message_and_the_undo_label_names_the_reached_point(window, qtbot):
    s = window.session
    j = s.skeleton.joint_index("RWRIST")
    sh = s.posed().positions[s.skeleton.joint_index("RSHOULDER")]
    far = sh + [-120.0, 0.0, 0.0]  # twice the arm's length out to the side
    drag(window, qtbot, [sh + [-40.0, -20.0, 0.0], far])
    assert window.undo_stack.count() == 1
    text, level = window.message_bar.last_message
    where = s.posed().positions[j]
    assert level == "warning" and text.startswith("RWRIST stops at") and "too far" in text
    label = window.undo_stack.text(0)
    x, y, z = where
    assert label == f"position RWRIST at ({x:.4g}, {y:.4g}, {z:.4g})"
    assert np.linalg.norm(where - sh) == pytest.approx(57.0, abs=0.5)  # stretched out, not at the goal


def test_counts_are_singular_for_one():
    assert count_of(1, "frame") == "1 frame" and count_of(2, "frame") == "2 frames"
    assert count_of(0, "key-frame") == "0 key-frames"


def test_a_one_frame_film_says_one_key_frame(window):
    assert "1 key-frame ·" in window.message_bar.frame_label.text()
