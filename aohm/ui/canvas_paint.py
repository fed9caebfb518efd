"""The canvas's picture: drawn off screen by the Qt-free renderer of ``aohm.render`` (the
shared EGL context of ``aohm.render.offscreen``), read back and painted as an image, only the
rectangles that changed (:mod:`aohm.render.damage`).

One concept: turning the scene into pixels on the widget. What is shown is
:mod:`aohm.ui.canvas`'s; the mouse is :mod:`aohm.ui.canvas_events`'.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QCoreApplication, QEvent, QPointF, QRect, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QRegion
from PySide6.QtWidgets import QWidget

from aohm.render.offscreen import RenderError, standalone_context
from aohm.render.readback import PictureReader
from aohm.render.renderer import FigureRenderer

PRESENT = QEvent.Type(QEvent.registerEventType())  # "draw what changed" (posted by update())


class CanvasPainting:
    """The painting half of :class:`aohm.ui.canvas.FigureCanvas` (a QWidget)."""

    def _init_painting(self) -> None:
        # the picture is drawn off screen (EGL) and painted as an image: a QOpenGLWidget makes
        # Qt compose the whole window through OpenGL on every frame, which on software GL
        # (llvmpipe under Xvfb) cost 20 ms at 1400×900 against 2 for this copy
        self.setAttribute(Qt.WA_OpaquePaintEvent)
        self.setAttribute(Qt.WA_NoSystemBackground)
        self._fbo = None
        self._colour = None
        self._depth = None
        self._picture = None  # (pixels, width, height) of the last picture: (H, W, 4) uint8, top row first
        self._image = None  # a QImage over those pixels (no copy)
        self._reader = None
        self._stale = True  # the scene changed since the picture was drawn
        # what changed is drawn once, after every change of the event that caused it (a pose,
        # the selection, the swivel circle) has come in: by an event posted at high priority,
        # so it is drawn before Qt's pending repaint of the other widgets (the panel, the
        # message bar) and the canvas's rectangles are painted and sent with theirs, in one go
        self._present_posted = False
        self._ctx = None
        self._renderer = None
        self.gl_error: str | None = None
        #: pictures painted so far, and a callable run after each (``aohm bench ui`` waits on it)
        self.paint_count = 0
        self.after_paint = None

    def update(self, *args) -> None:
        """Something shown changed (with no arguments; with a rectangle or region, Qt's own
        repaint of it): it is drawn once, on the next pass of the event loop."""
        if args:
            QWidget.update(self, *args)
            return
        self._stale = True
        if not self._present_posted:
            self._present_posted = True
            QCoreApplication.postEvent(self, QEvent(PRESENT), Qt.HighEventPriority.value)

    def customEvent(self, event) -> None:
        if event.type() == PRESENT:
            self._present()

    def _present(self) -> None:
        """Draw what changed and have Qt paint those rectangles (the whole widget when all)."""
        self._present_posted = False
        if self._stale and self.isVisible():
            self._repaint_rects(self._render())

    def _repaint_rects(self, rects, covered=None) -> None:
        """Have Qt paint the GL rectangles ``rects`` drawn (None: all; []: nothing changed),
        but for what the paint under way (``covered``) paints anyway."""
        if covered is not None:
            if rects is None or self._picture is None:
                region = QRegion(self.rect())
            else:
                region = QRegion()
                for rect in self._widget_rects(rects):
                    region = region.united(rect)
            left = region.subtracted(covered)
            if not left.isEmpty():
                QWidget.update(self, left)
            return
        if rects is None or self._picture is None:
            QWidget.update(self)
            return
        if not rects:  # nothing visible changed: one pixel, so a picture still follows the change
            QWidget.update(self, QRect(0, 0, 1, 1))
            return
        for rect in self._widget_rects(rects):
            QWidget.update(self, rect)

    def _widget_rects(self, rects) -> list:
        """GL rectangles of the picture (rows from the bottom, device pixels) as widget ones."""
        r = self.devicePixelRatioF()
        height = self._picture[2]
        out = []
        for x, y, w, h in rects:
            top = height - y - h
            x0, y0 = int(np.floor(x / r)), int(np.floor(top / r))
            out.append(QRect(x0, y0, int(np.ceil((x + w) / r)) - x0, int(np.ceil((top + h) / r)) - y0))
        return out

    def grab_image(self) -> np.ndarray:
        """The canvas as (H, W, 3) uint8, row 0 at the top (what has changed drawn now)."""
        self._repaint_rects(self._render())  # what was drawn goes to the screen too
        if self._picture is None:
            w, h = self._device_size()
            return np.zeros((h, w, 3), np.uint8)
        return self._picture[0][:, :, :3].copy()

    # --- GL --------------------------------------------------------------------------------
    def _ensure_renderer(self) -> bool:
        if self._renderer is not None:
            return True
        if self.gl_error is not None:
            return False
        try:
            self._ctx = standalone_context()
            with self._ctx:
                self._renderer = FigureRenderer(self._ctx)
        except Exception as e:  # keep the editor usable: the canvas says why it is blank
            self._ctx, self._renderer = None, None
            self.gl_error = f"OpenGL 3.3 is not available: {e}"
            return False
        return True

    def _render(self):
        """Draw what changed into the off-screen picture (at device pixels) and read it back;
        returns the GL rectangles drawn (x, y, w, h; rows from the bottom), None for all."""
        self._stale = False
        if not self._ensure_renderer():
            return None
        w, h = self._device_size()
        self._before_draw(w, h)
        ctx = self._ctx
        with ctx:
            fresh = self._fbo is None or self._fbo.size != (w, h) or self._picture is None
            if self._fbo is None or self._fbo.size != (w, h):
                if self._fbo is not None:
                    self._fbo.release()
                    self._colour.release()
                    self._depth.release()
                self._colour = ctx.renderbuffer((w, h), 4)
                self._depth = ctx.depth_renderbuffer((w, h))  # for the shaded solid mode
                self._fbo = ctx.framebuffer(color_attachments=[self._colour], depth_attachment=self._depth)
            if self._picture is None or self._picture[1:] != (w, h):
                pixels = np.zeros((h, w, 4), np.uint8)
                self._picture = (pixels, w, h)
                self._image = QImage(pixels.data, w, h, 4 * w, QImage.Format_RGBX8888)
            if self._reader is None:
                self._reader = PictureReader(ctx)
            self._fbo.use()
            # a framebuffer just made holds nothing yet: the first picture in it is a full one
            rects = self._renderer.draw(self.scene, self.views, w, h, self._fbo, partial=not fresh)
            try:
                self._reader.read(self._fbo, self._picture[0], rects)  # waits for the picture
            except RenderError as e:
                # a GL error in the readback: said (once), not raised into Qt's paint; the picture
                # may be half read, so the next one, after the next change, is drawn and read whole
                self._picture = self._image = None
                said, self.gl_error = self.gl_error, str(e)
                if said != self.gl_error:
                    self.drawFailed.emit(self.gl_error)
                return None
        self.gl_error = None
        return rects

    def paintEvent(self, event) -> None:
        failed = self._picture is None and self._renderer is not None and self.gl_error is not None
        if (
            self._stale
            or (self._picture is None and not failed)
            or (self._picture is not None and self._picture[1:] != self._device_size())
        ):
            # Qt asks before the change was drawn (shown, resized, repaint()): draw it now, and
            # have the part drawn that this paint does not cover painted too
            self._repaint_rects(self._render(), covered=event.region())
        p = QPainter(self)
        if self._picture is None:
            p.fillRect(self.rect(), QColor(30, 33, 38))
            p.setPen(QColor(220, 220, 220))
            p.drawText(self.rect(), Qt.AlignCenter, self.gl_error or "")
            p.end()
            return
        img = self._image
        r = self.devicePixelRatioF()
        img.setDevicePixelRatio(r)
        # only what Qt asks for: the rectangles drawn anew (the pixels are rows from the top,
        # read so by the PictureReader: no flip, no conversion but Qt's own to the screen)
        for rect in event.region():
            p.drawImage(
                rect,
                img,
                QRect(
                    int(rect.x() * r),
                    int(rect.y() * r),
                    int(np.ceil(rect.width() * r)),
                    int(np.ceil(rect.height() * r)),
                ),
            )
        self._paint_over(p)
        p.end()
        self.paint_count += 1
        if self.after_paint is not None:
            self.after_paint(self)

    def _paint_over(self, painter) -> None:
        """What Qt paints over the picture (the box of a box select); nothing here."""

    def release(self) -> None:
        """Free the canvas's GL objects (the shared off-screen context stays)."""
        if self._ctx is None:
            return
        with self._ctx:
            for obj in (self._fbo, self._colour, self._depth):
                if obj is not None:
                    obj.release()
            if self._renderer is not None:
                self._renderer.release()
        self._fbo = self._colour = self._renderer = None
        self._picture = self._image = None
        self._stale = True

    def _device_size(self) -> tuple[int, int]:
        r = self.devicePixelRatioF()
        return max(int(round(self.width() * r)), 1), max(int(round(self.height() * r)), 1)

    def _device_pos(self, pos: QPointF) -> tuple[float, float]:
        r = self.devicePixelRatioF()
        return pos.x() * r, pos.y() * r
