"""Cameras: the thesis's TOP, FRONT, SIDE and ISOMETRIC views, parallel or perspective.

Axes (docs/design.md section 3): Y up, the figure faces +Z, +X is its left. FRONT looks along −Z,
SIDE along −X, TOP along −Y (the figure's front towards the bottom of the picture, as a top
view sits above a front view in a drawing), ISOMETRIC along −(1, 1, 1).

A camera is an orbit about a target: yaw about Y and pitch above the ground give the direction
*towards* the eye. ``half_height`` is the world half-height the view shows at the target;
SCALE (thesis App. B, "a percentage factor of the present scale", default 1) magnifies the
picture about its centre in both projections, so 200 % makes the figure exactly twice as tall.
PERSPECT / INV-PERS (thesis App. B) switch between perspective and parallel projection; the
perspective eye sits where the target plane shows the same half-height, so switching keeps
the figure about the same size.

Image coordinates everywhere here are pixels (column, row) with row 0 at the top, as in
numpy images and Qt mouse events; a viewport is (x, y_top, width, height).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from aohm.model.rotation import wrap_degrees

VIEW_NAMES = ("front", "side", "top", "iso")
VIEW_TITLES = {"front": "FRONT", "side": "SIDE", "top": "TOP", "iso": "ISOMETRIC"}

#: (yaw, pitch) in degrees of each standard view
STANDARD_VIEWS = {
    "front": (0.0, 0.0),
    "side": (90.0, 0.0),
    "top": (0.0, 90.0),
    "iso": (45.0, math.degrees(math.asin(1 / math.sqrt(3)))),
}


@dataclass
class Camera:
    yaw: float = 0.0  # degrees about +Y
    pitch: float = 0.0  # degrees above the ground plane, −90..90
    target: np.ndarray = field(default_factory=lambda: np.array([0.0, 90.0, 0.0]))
    half_height: float = 110.0  # cm shown from the centre to the top of the view
    perspective: bool = False
    scale: float = 1.0  # SCALE as a factor (1 = 100 %)
    fov: float = 35.0  # vertical field of view of perspective, degrees

    @classmethod
    def standard(cls, view: str, **kw) -> "Camera":
        yaw, pitch = STANDARD_VIEWS[view]
        return cls(yaw=yaw, pitch=pitch, **kw)

    def copy(self) -> "Camera":
        return replace(self, target=np.array(self.target, float))

    # --- frame of the eye ------------------------------------------------------------------
    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(right, up, back): back points from the target towards the eye."""
        y, p = math.radians(self.yaw), math.radians(self.pitch)
        cy, sy, cp, sp = math.cos(y), math.sin(y), math.cos(p), math.sin(p)
        back = np.array([cp * sy, sp, cp * cy])
        right = np.array([cy, 0.0, -sy])
        up = np.array([-sp * sy, cp, -sp * cy])  # back × right, written out (np.cross is slow per call)
        return right, up, back

    @property
    def distance(self) -> float:
        """Eye to target for perspective (cm)."""
        return self.half_height / math.tan(math.radians(self.fov) / 2)

    def eye(self) -> np.ndarray:
        return np.asarray(self.target, float) + self.basis()[2] * self.distance

    def view_matrix(self) -> np.ndarray:
        r, u, b = self.basis()
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = r, u, b
        origin = self.eye() if self.perspective else np.asarray(self.target, float)
        m[:3, 3] = -m[:3, :3] @ origin
        return m

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """Clip from eye coordinates; aspect = width / height of the viewport."""
        m = np.zeros((4, 4))
        if self.perspective:
            d = self.distance
            near, far = max(d * 0.02, 1.0), d + 20000.0
            f = self.scale / math.tan(math.radians(self.fov) / 2)
            m[0, 0], m[1, 1] = f / aspect, f
            m[2, 2], m[2, 3] = -(far + near) / (far - near), -2 * far * near / (far - near)
            m[3, 2] = -1.0
        else:
            h = self.half_height / self.scale
            depth = 20000.0
            m[0, 0], m[1, 1] = 1 / (h * aspect), 1 / h
            m[2, 2] = -1 / depth
            m[3, 3] = 1.0
        return m

    def matrix(self, aspect: float) -> np.ndarray:
        return self.projection_matrix(aspect) @ self.view_matrix()

    # --- projection helpers ----------------------------------------------------------------
    def project(self, points, viewport) -> np.ndarray:
        """World points (..., 3) → pixels (..., 2) (column, row-from-top) in the viewport;
        points behind a perspective eye come back as NaN."""
        x, y, w, h = viewport
        p = np.asarray(points, float)
        clip = np.einsum("ab,...b->...a", self.matrix(w / h), np.concatenate([p, np.ones(p.shape[:-1] + (1,))], -1))
        wc = clip[..., 3:4]
        ndc = np.where(wc > 1e-9, clip[..., :2] / np.where(wc > 1e-9, wc, 1), np.nan)
        return np.stack([x + (ndc[..., 0] + 1) * 0.5 * w, y + (1 - ndc[..., 1]) * 0.5 * h], -1)

    def ray(self, pixel, viewport) -> tuple[np.ndarray, np.ndarray]:
        """World ray (origin, unit direction) through a pixel of the viewport."""
        x, y, w, h = viewport
        nx = (pixel[0] - x) / w * 2 - 1
        ny = 1 - (pixel[1] - y) / h * 2
        inv = np.linalg.inv(self.matrix(w / h))
        a = inv @ np.array([nx, ny, -1.0, 1.0])
        b = inv @ np.array([nx, ny, 1.0, 1.0])
        a, b = a[:3] / a[3], b[:3] / b[3]
        d = b - a
        return a, d / np.linalg.norm(d)

    def unproject(self, pixel, viewport, through=None, normal=None) -> np.ndarray:
        """The world point under a pixel on a plane: by default the view's plane (facing the
        eye) through ``through`` (the target if not given); ``normal`` picks another plane,
        e.g. the 3-D cursor's active plane. A plane seen edge-on falls back to the view plane."""
        o, d = self.ray(pixel, viewport)
        p0 = np.asarray(self.target if through is None else through, float)
        n = self.basis()[2] if normal is None else np.asarray(normal, float)
        denom = float(d @ n)
        if abs(denom) < 1e-6:
            n = self.basis()[2]
            denom = float(d @ n)
        return o + d * (float((p0 - o) @ n) / denom)

    # --- mouse: orbit, pan, zoom, frame ----------------------------------------------------
    def orbit(self, dx: float, dy: float, degrees_per_pixel: float = 0.4) -> None:
        self.yaw = float(wrap_degrees(self.yaw - dx * degrees_per_pixel))
        self.pitch = float(np.clip(self.pitch + dy * degrees_per_pixel, -90.0, 90.0))

    def pan(self, dx: float, dy: float, viewport_height: float) -> None:
        """Move the picture with the mouse by (dx, dy) pixels (row downwards)."""
        r, u, _ = self.basis()
        cm_per_pixel = 2 * self.half_height / self.scale / viewport_height
        self.target = np.asarray(self.target, float) + (-dx * r + dy * u) * cm_per_pixel

    def zoom(self, factor: float) -> None:
        """factor > 1 brings the figure closer."""
        self.half_height = float(np.clip(self.half_height / factor, 1.0, 1e5))

    def frame(self, points, aspect: float, margin: float = 1.1) -> None:
        """Centre and fit the points (N, 3) in this view at the current SCALE (the fit is made
        for SCALE 100 %, so SCALE keeps magnifying the framed picture)."""
        p = np.asarray(points, float).reshape(-1, 3)
        p = p[np.isfinite(p).all(1)]
        if not len(p):
            return
        lo, hi = p.min(0), p.max(0)
        self.target = (lo + hi) / 2
        r, u, _ = self.basis()
        rel = p - self.target
        half = max(np.abs(rel @ u).max(), np.abs(rel @ r).max() / aspect, 1.0)
        if self.perspective:
            # nearer points look bigger: pull back by the depth the figure has towards the eye
            half += np.abs(rel @ self.basis()[2]).max() * math.tan(math.radians(self.fov) / 2)
        self.half_height = float(half * margin)
