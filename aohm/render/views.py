"""Layouts of the canvas: one view, or the thesis's multi-view (section 4.2, Fig. B.3).

The multi-view puts TOP above FRONT and SIDE beside FRONT, as a drawing's projections are
laid out, with the ISOMETRIC view in the remaining quarter. Each view keeps its own camera;
SCALE and the projection apply to all of them (thesis App. B: SCALE scales "both the single
and multi views").
"""

from __future__ import annotations

import numpy as np

from aohm.errors import AohmError
from aohm.render.camera import VIEW_NAMES, Camera

LAYOUTS = ("quad", *VIEW_NAMES)
#: quarter of the quad layout for each view: (column, row) with row 0 at the top
QUAD_CELLS = {"top": (0, 0), "iso": (1, 0), "front": (0, 1), "side": (1, 1)}


class ViewError(AohmError):
    """An unknown view or layout name."""


class Views:
    """The cameras of the four views, the current layout, SCALE and projection."""

    def __init__(self, layout: str = "quad", perspective: bool = False, scale: float = 1.0):
        self.cameras = {v: Camera.standard(v) for v in VIEW_NAMES}
        self.layout = "quad"
        self.set_layout(layout)
        self.set_perspective(perspective)
        self.set_scale(scale * 100)

    def set_layout(self, name: str) -> None:
        if name not in LAYOUTS:
            raise ViewError(f"unknown view {name!r} (choose one of {', '.join(LAYOUTS)})")
        self.layout = name

    @property
    def perspective(self) -> bool:
        return self.cameras["front"].perspective

    def set_perspective(self, on: bool) -> None:
        for c in self.cameras.values():
            c.perspective = bool(on)

    @property
    def scale_percent(self) -> float:
        return self.cameras["front"].scale * 100

    def set_scale(self, percent: float) -> None:
        percent = float(percent)
        if not np.isfinite(percent) or not 1 <= percent <= 10000:
            raise ViewError(f"SCALE {percent:g} % is out of range (1 to 10000 %)")
        for c in self.cameras.values():
            c.scale = percent / 100

    def scale_by(self, percent: float) -> None:
        """The thesis's SCALE button: a percentage of the present scale."""
        self.set_scale(self.scale_percent * float(percent) / 100)

    def viewports(self, width: int, height: int) -> list[tuple[str, tuple[int, int, int, int]]]:
        """[(view name, (x, y_top, w, h))] for a canvas of the given pixel size."""
        if self.layout != "quad":
            return [(self.layout, (0, 0, width, height))]
        w0, h0 = width // 2, height // 2
        cols = ((0, w0), (w0, width - w0))
        rows = ((0, h0), (h0, height - h0))
        return [(v, (cols[c][0], rows[r][0], cols[c][1], rows[r][1])) for v, (c, r) in QUAD_CELLS.items()]

    def view_at(self, x: float, y: float, width: int, height: int):
        """(view name, viewport) under a pixel, or None outside the canvas."""
        for name, vp in self.viewports(width, height):
            vx, vy, vw, vh = vp
            if vx <= x < vx + vw and vy <= y < vy + vh:
                return name, vp
        return None

    def free_view(self, name: str) -> bool:
        """Can this view orbit? The isometric one, and any view shown alone."""
        return self.layout != "quad" or name == "iso"

    def frame(self, points, width: int, height: int, shared: bool = True) -> None:
        """Frame the figure: centre it in every view and fit it. The views of the multi-view
        share one scale, as the projections of a drawing do, so a length reads the same in
        each of them and the 3-D cursor moves the same number of pixels. A view shown alone
        is fitted on its own (a TOP view sees a figure far smaller than FRONT does), and so is
        each view with ``shared`` off (``aohm render``: the figure fills every picture)."""
        sizes = dict(self.viewports(width, height))
        quad = dict(Views(layout="quad").viewports(width, height))
        for name, cam in self.cameras.items():
            vp = sizes.get(name) or quad[name]
            cam.frame(points, vp[2] / max(vp[3], 1))
        if self.layout == "quad" and shared:
            common = max(c.half_height for c in self.cameras.values())
            for cam in self.cameras.values():
                cam.half_height = common
