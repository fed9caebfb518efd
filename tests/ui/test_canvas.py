"""The on-screen canvas (under Xvfb): it draws the figure, picks and drags joints, orbits,
pans, zooms and moves the 3-D cursor in its active plane."""

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from aohm.model.pose import Pose


@pytest.fixture
def canvas(qtbot, skeleton):
    from aohm.ui.canvas import FigureCanvas

    c = FigureCanvas(skeleton=skeleton)
    qtbot.addWidget(c)
    c.resize(400, 300)
    c.show()
    qtbot.waitExposed(c)
    c.grab_image()  # paints once: makes the context and frames the figure
    if c.gl_error:
        pytest.skip(c.gl_error)
    return c


def background(c):
    return np.round(np.asarray(c.scene.theme.background) * 255)


def figure_pixels(img, c):
    return (np.abs(img.astype(int) - background(c)).sum(-1) > 24).sum()


def joint_point(c, index, view=None):
    """Where a joint is drawn, in widget coordinates, and the view it is in."""
    w, h = c._device_size()
    ports = dict(c.views.viewports(w, h))
    name = view or next(iter(ports))
    xy = c.views.cameras[name].project(c.scene.posed.positions[index], ports[name])
    r = c.devicePixelRatioF()
    return QPoint(int(round(xy[0] / r)), int(round(xy[1] / r))), name


def test_the_canvas_draws_the_figure_in_four_views(canvas):
    img = canvas.grab_image()
    assert img.shape[:2] == (300, 400)
    for y0, x0 in ((0, 0), (0, 200), (150, 0), (150, 200)):
        assert figure_pixels(img[y0 + 20 : y0 + 145, x0 + 5 : x0 + 195], canvas) > 50


def test_layout_and_scale_change_the_picture(canvas):
    quad = canvas.grab_image()
    canvas.set_layout("front")
    front = canvas.grab_image()
    assert (quad != front).any()
    canvas.set_scale(50)
    assert (canvas.grab_image() != front).any()


def test_click_on_a_joint_selects_it(canvas, qtbot, skeleton):
    canvas.set_layout("front")
    canvas.grab_image()
    knee = skeleton.index["LKNEE"]
    pos, _ = joint_point(canvas, knee, "front")
    with qtbot.waitSignal(canvas.jointClicked) as sig:
        qtbot.mouseClick(canvas, Qt.LeftButton, pos=pos)
    assert sig.args == [knee]


def test_drag_on_a_joint_reports_goals_in_the_views_plane_through_it(canvas, qtbot, skeleton):
    canvas.set_layout("front")
    canvas.grab_image()
    wrist = skeleton.index["RWRIST"]
    start = canvas.scene.posed.positions[wrist].copy()
    pos, _ = joint_point(canvas, wrist, "front")
    got = []
    canvas.jointDragged.connect(lambda j, xyz: got.append((j, xyz)))
    with qtbot.waitSignal(canvas.jointDragStarted):
        qtbot.mousePress(canvas, Qt.LeftButton, pos=pos)
    qtbot.mouseMove(canvas, pos + QPoint(20, -15))
    with qtbot.waitSignal(canvas.jointDragFinished) as fin:
        qtbot.mouseRelease(canvas, Qt.LeftButton, pos=pos + QPoint(20, -15))
    assert got and got[-1][0] == wrist
    goal = fin.args[1]
    assert goal[2] == pytest.approx(start[2])  # FRONT: the X-Y plane through the joint
    assert goal[0] > start[0] and goal[1] > start[1]  # right and up on screen = +X, +Y


def test_drag_on_empty_space_orbits_the_isometric_view_and_wheel_zooms(canvas, qtbot):
    iso = canvas.views.cameras["iso"]
    front = canvas.views.cameras["front"]
    yaw, front_yaw = iso.yaw, front.yaw
    empty = QPoint(390, 10)  # top right corner: the ISOMETRIC view
    qtbot.mousePress(canvas, Qt.LeftButton, pos=empty)
    qtbot.mouseMove(canvas, empty + QPoint(-30, 0))
    qtbot.mouseRelease(canvas, Qt.LeftButton, pos=empty + QPoint(-30, 0))
    assert iso.yaw != yaw and front.yaw == front_yaw
    h = iso.half_height
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QWheelEvent
    from PySide6.QtWidgets import QApplication

    ev = QWheelEvent(
        QPointF(350, 50),
        QPointF(canvas.mapToGlobal(QPoint(350, 50))),
        QPoint(0, 0),
        QPoint(0, 120),
        Qt.NoButton,
        Qt.NoModifier,
        Qt.NoScrollPhase,
        False,
    )
    QApplication.sendEvent(canvas, ev)
    assert iso.half_height < h


def test_right_drag_pans(canvas, qtbot):
    cam = canvas.views.cameras["front"]
    target = cam.target.copy()
    p = QPoint(100, 280)  # the FRONT view, bottom left
    qtbot.mousePress(canvas, Qt.RightButton, pos=p)
    qtbot.mouseMove(canvas, p + QPoint(10, 0))
    qtbot.mouseRelease(canvas, Qt.RightButton, pos=p + QPoint(10, 0))
    assert cam.target[0] < target[0]  # the picture moved right


def test_cursor_moves_in_its_active_plane(canvas, qtbot):
    canvas.set_layout("iso")
    canvas.set_cursor([0.0, 100.0, 10.0], "zx")
    canvas.grab_image()
    moved = []
    canvas.cursorMoved.connect(lambda xyz: moved.append(np.asarray(xyz)))
    p = QPoint(150, 200)
    qtbot.mousePress(canvas, Qt.LeftButton, pos=p)
    qtbot.mouseMove(canvas, p + QPoint(25, 10))
    qtbot.mouseRelease(canvas, Qt.LeftButton, pos=p + QPoint(25, 10))
    assert moved and all(m[1] == pytest.approx(100.0) for m in moved)  # Z-X plane: y stays
    assert canvas.cycle_cursor_plane() == "xy"


def test_pose_onion_path_swivel_and_selection_redraw(canvas, skeleton):
    from aohm.io.film import load_film
    from aohm import DATA_DIR

    film = load_film(DATA_DIR.parent / "films" / "wave.film")
    canvas.set_film(film, 3)
    a = canvas.grab_image()
    canvas.set_onion(True, 2, 2)
    canvas.set_path_joint(skeleton.index["RWRIST"])
    canvas.set_selected_joint(skeleton.index["RELBOW"])
    b = canvas.grab_image()
    assert (a != b).any()
    pose = Pose.initial(skeleton)
    canvas.set_pose(pose)
    canvas.set_swivel(None)
    canvas.frame_figure()
    assert figure_pixels(canvas.grab_image(), canvas) > 100


def test_an_off_screen_render_does_not_blank_the_canvas(canvas, skeleton):
    """EGL (export) and GLX (Qt) contexts share the process: neither may be left in the way."""
    from aohm.render.offscreen import OffscreenRenderer, RenderError, framed_views
    from aohm.render.scene import Scene

    try:
        off = OffscreenRenderer(64, 48)
    except RenderError as e:
        pytest.skip(str(e))
    sc = Scene(skeleton)
    assert off.render(sc, framed_views(sc, 64, 48)).any()
    canvas.update()
    assert figure_pixels(canvas.grab_image(), canvas) > 100
    assert off.render(sc, framed_views(sc, 64, 48)).any()


def _walk(skeleton, frames=60, step=10.0):
    from aohm.model.film import Film

    pose = Pose.initial(skeleton)
    roots = np.repeat(pose.root[None], frames, axis=0).astype(float)
    roots[:, 2] += step * np.arange(frames)  # 6 m along +Z
    angles = np.repeat(pose.angles[None], frames, axis=0).astype(float)
    return Film(skeleton, roots, angles, np.ones(frames, bool))


def test_stepping_frames_reuses_the_film_kinematics_and_draws_the_frame(canvas, skeleton):
    film = _walk(skeleton)
    canvas.set_film(film, 1)
    canvas.set_onion(True, 2, 2)
    _ = canvas.scene.film_posed  # cached, as the motion path or framing the film leaves it
    cached = canvas.scene._film_posed
    first = canvas.grab_image()
    canvas.set_current(4)
    assert canvas.scene._film_posed is cached
    assert canvas.scene.posed.positions[0, 2] == pytest.approx(film.roots[3, 2])
    assert (canvas.grab_image() != first).any()


def test_frame_figure_fits_the_pose_and_frame_film_the_whole_walk(canvas, skeleton):
    film = _walk(skeleton)
    canvas.set_film(film, 30)
    canvas.frame_figure()
    pose_half = canvas.views.cameras["side"].half_height
    assert canvas.views.cameras["side"].target[2] == pytest.approx(film.roots[29, 2], abs=40)
    canvas.frame_film()
    film_half = canvas.views.cameras["side"].half_height
    # the side view sees the 6 m walk across: fitting it makes the figure several times smaller
    assert film_half > 2.5 * pose_half
    canvas.frame_figure()
    assert canvas.views.cameras["side"].half_height == pytest.approx(pose_half)
    assert figure_pixels(canvas.grab_image(), canvas) > 100


def _full_picture(c):
    """What a fresh renderer draws of the canvas's scene and views, from scratch."""
    from aohm.render.offscreen import OffscreenRenderer

    w, h = c._device_size()
    off = OffscreenRenderer(w, h, ctx=c._ctx)
    try:
        return off.render(c.scene, c.views)
    finally:
        off.release()


#: the bits of red, green and blue a 16-bit X screen (pytest-xvfb's) keeps: 5, 6, 5
DEPTH_16 = np.array([3, 2, 3], np.uint8)


def _on_screen(c, qtbot):
    """The canvas as the X server shows it (after the pending picture is painted and sent)."""
    from PySide6.QtGui import QImage

    qtbot.waitUntil(lambda: not c._stale and not c._present_posted)
    qtbot.wait(30)
    img = c.screen().grabWindow(c.winId()).toImage().convertToFormat(QImage.Format.Format_RGB32)
    w, h = img.width(), img.height()
    rows = np.frombuffer(img.constBits(), np.uint8, count=img.bytesPerLine() * h).reshape(h, -1)
    return rows[:, : 4 * w].reshape(h, w, 4)[:, :, [2, 1, 0]]  # B, G, R, X in memory


def test_a_posed_arm_repaints_only_round_the_arm_and_the_screen_matches_a_full_redraw(canvas, qtbot, skeleton):
    # the selection's rotate rings come and go with it (tests/ui/test_view_handles.py checks
    # they too match a full redraw); here the arm's own damage is measured
    canvas.set_handles(False)
    painted = []
    canvas.after_paint = lambda c: painted.append(c.paint_count)
    _on_screen(canvas, qtbot)
    regions = []
    original = type(canvas)._repaint_rects

    def spy(self, rects):
        regions.append(rects)
        return original(self, rects)

    canvas._repaint_rects = spy.__get__(canvas)
    for k in range(1, 5):
        pose = canvas.scene.pose.copy()
        pose.angles[skeleton.index["RELBOW"], 0] += 9.0 * k
        canvas.set_pose(pose)
        canvas.set_selected_joint(skeleton.index["RWRIST"] if k % 2 else None)
        screen = _on_screen(canvas, qtbot)
        assert np.array_equal(screen >> DEPTH_16, _full_picture(canvas) >> DEPTH_16)
    w, h = canvas._device_size()
    assert regions and all(r is not None and sum(a[2] * a[3] for a in r) < 0.3 * w * h for r in regions)


def test_one_event_of_several_changes_draws_once(canvas, qtbot, skeleton):
    _on_screen(canvas, qtbot)
    drawn = []
    original = type(canvas)._render
    canvas._render = (lambda self: drawn.append(1) or original(self)).__get__(canvas)
    pose = canvas.scene.pose.copy()
    pose.angles[skeleton.index["LKNEE"], 0] += 20.0
    canvas.set_pose(pose)
    canvas.set_selected_joint(skeleton.index["LKNEE"])
    canvas.set_onion(False)
    _on_screen(canvas, qtbot)
    assert drawn == [1]


def test_a_picture_grabbed_before_it_was_shown_still_reaches_the_screen(canvas, qtbot, skeleton):
    _on_screen(canvas, qtbot)
    pose = canvas.scene.pose.copy()
    pose.angles[skeleton.index["LSHOULDER"], 0] += 35.0
    canvas.set_pose(pose)
    grabbed = canvas.grab_image()  # draws the change now, before its posted drawing runs
    screen = _on_screen(canvas, qtbot)
    assert np.array_equal(screen >> DEPTH_16, grabbed >> DEPTH_16)
    assert np.array_equal(grabbed, _full_picture(canvas))
