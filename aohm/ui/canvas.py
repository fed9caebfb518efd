"""The figure on screen: a widget showing the pictures of the Qt-free renderer of
``aohm.render``, the views' handles over the selected joint, and the animator's mouse.

The widget is put together from one part per concept: what it shows (this module: the film,
the pose, the selection and the display settings), its picture (:mod:`aohm.ui.canvas_paint`),
its cameras and picking (:mod:`aohm.ui.canvas_navigation`), the handles and the keyboard drags
(:mod:`aohm.ui.canvas_handles`), and the mouse and keys (:mod:`aohm.ui.canvas_events`, whose
docstring lists what each button does).
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QWidget

from aohm.io.figure import default_skeleton
from aohm.model.pose import Pose
from aohm.render.overlays import PLANES
from aohm.render.scene import Scene
from aohm.render.views import Views
from aohm.ui.canvas_events import CLICK_SLOP, CanvasEvents
from aohm.ui.canvas_handles import CanvasHandles
from aohm.ui.canvas_navigation import PICK_RADIUS, CanvasNavigation
from aohm.ui.canvas_paint import PRESENT, CanvasPainting

__all__ = ["CLICK_SLOP", "PICK_RADIUS", "PRESENT", "FigureCanvas"]


class FigureCanvas(CanvasEvents, CanvasHandles, CanvasNavigation, CanvasPainting, QWidget):
    jointDragStarted = Signal(int)
    jointDragged = Signal(int, object)
    jointDragFinished = Signal(int, object)
    jointClicked = Signal(int)
    #: Shift-click on a joint: it joins the selection, or leaves it
    jointShiftClicked = Signal(int)
    #: Shift-drag on empty space: the joints inside the box (added to the selection)
    jointsBoxed = Signal(object)
    #: a ring (or R): (joint, degree of freedom) and the degrees turned since the press
    ringDragStarted = Signal(int, int)
    ringDragged = Signal(int, int, float)
    ringDragFinished = Signal(int, int, float)
    #: an arrow (or G): the body's move since the press, cm (3,)
    bodyDragStarted = Signal()
    bodyDragged = Signal(object)
    bodyDragFinished = Signal(object)
    #: Esc (or a right click in R or G): the drag under way is to be put back
    dragCancelled = Signal()
    cursorMoved = Signal(object)
    #: the picture could not be drawn or read back: the message (the window says it)
    drawFailed = Signal(str)

    def __init__(self, parent=None, skeleton=None, theme: str = "dark"):
        QWidget.__init__(self, parent)
        self._init_painting()
        self._init_handles()
        if skeleton is None:
            skeleton = default_skeleton()
        self.scene = Scene(skeleton, theme)
        self.views = Views("quad")
        self._framed = False
        self._drag = None  # what the left button (or R, G) is doing: dict
        self._last = None  # last mouse position (device pixels) for orbit/pan
        self.setMinimumSize(160, 120)
        self.setFocusPolicy(Qt.StrongFocus)
        self.setMouseTracking(True)  # a handle under the pointer lights up; R and G follow it

    # --- what to show ----------------------------------------------------------------------
    def set_skeleton(self, skeleton) -> None:
        if skeleton is not self.scene.skeleton:
            self.scene = _rebuilt(self.scene, skeleton)
            self._framed = False
        self.update()

    def set_pose(self, pose: Pose | None) -> None:
        self.scene.set_pose(pose)
        self.update()

    def set_film(self, film, current: int = 1, revision=None, pose=None) -> None:
        """Show frame ``current`` (1-based) of the film; the film also feeds the onion skin and
        motion paths. A later :meth:`set_pose` shows an edited pose in its place. The camera
        does not move: call :meth:`frame_figure` to fit a newly loaded film."""
        if film is not None and film.skeleton is not self.scene.skeleton:
            self.set_skeleton(film.skeleton)
        # the camera stays where the animator put it (undo and redo replace the film object);
        # a new figure is framed automatically, a new film by frame_figure()
        self.scene.set_film(film, current, revision, pose)
        self.update()

    def set_current(self, current: int) -> None:
        """Step to frame ``current`` (1-based) of the film shown: the film's forward kinematics
        stays cached while its arrays are unchanged, so onion skin costs its few frames per
        step, not the whole film."""
        self.scene.set_current(current)
        self.update()

    def set_layout(self, name: str) -> None:
        self.views.set_layout(name)
        self._framed = False  # a new layout needs its own fit
        self.update()

    def set_perspective(self, on: bool) -> None:
        self.views.set_perspective(on)
        self.update()

    def set_scale(self, percent: float) -> None:
        self.views.set_scale(percent)
        self.update()

    def scale_by(self, percent: float) -> None:
        """SCALE: a percentage of the present scale (ViewError outside 1 to 10000 %)."""
        self.views.scale_by(percent)
        self.update()

    def set_solid(self, on: bool) -> None:
        """Shaded solid boxes (as Blender's solid view) instead of the thesis's wire-frame."""
        self.scene.solid = bool(on)
        self.update()

    def set_balance(self, on: bool) -> None:
        """The centre of mass, its floor point and the support polygon."""
        self.scene.balance = bool(on)
        self.update()

    def set_xray(self, on: bool) -> None:
        """X-ray: the solid boxes see-through, with their edges drawn over them."""
        self.scene.xray = bool(on)
        self.update()

    def set_selected_joint(self, index, selection=None) -> None:
        """The active joint (its handles, its dot the largest) and the joints selected with it."""
        self.scene.selected = None if index is None else int(index)
        self.scene.selection = tuple(int(j) for j in (selection or ()))
        self.update()

    def set_onion(self, on: bool, before: int = 3, after: int = 3) -> None:
        self.scene.onion = bool(on)
        self.scene.onion_before, self.scene.onion_after = int(before), int(after)
        self.update()

    def set_path_joint(self, index) -> None:
        self.scene.path_joint = None if index is None else int(index)
        self.update()

    def set_cursor(self, xyz, plane: str = "xy") -> None:
        self.scene.set_cursor(xyz, plane)
        self.update()

    def cycle_cursor_plane(self) -> str:
        """X-Y → Y-Z → Z-X → X-Y (docs/design.md section 3); returns the new plane."""
        plane = PLANES[(PLANES.index(self.scene.cursor_plane) + 1) % len(PLANES)]
        self.scene.cursor_plane = plane
        self.update()
        return plane

    def set_swivel(self, swivel_circle) -> None:
        self.scene.swivel = swivel_circle
        self.update()

    def _before_draw(self, width: int, height: int) -> None:
        """Just before a picture: a new figure or layout framed, the body followed, the
        handles placed on the pose as it is now."""
        if not self._framed:
            # a new figure or layout: the whole film in view (a walk is not cut off)
            self.views.frame(self.scene.bounds_points(whole_film=True), width, height)
            self._framed = True
            self._follow_offsets()
        self._keep_following()
        self._refresh_handles()


def _rebuilt(old: Scene, skeleton) -> Scene:
    """A scene for another figure that keeps the display settings of the old one."""
    new = Scene(skeleton, old.theme)
    for attr in (
        "onion",
        "onion_before",
        "onion_after",
        "cursor",
        "cursor_plane",
        "grid",
        "axes",
        "labels",
        "solid",
        "xray",
        "markers",
    ):
        setattr(new, attr, getattr(old, attr))
    return new
