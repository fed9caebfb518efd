"""The moderngl drawing of a :class:`Scene` through a set of :class:`Views`.

One renderer serves the Qt canvas (a context Qt made current) and the off-screen exporter
(a standalone EGL context). Per draw it uploads one 3×4 matrix per joint per figure shown
(the current pose plus any onion-skin frames) and a small buffer of overlay lines; the box
geometry of the figure was uploaded once per skeleton.

Speed on software OpenGL (Mesa llvmpipe) is set by long thin triangles, not by vertex work:
a ground-grid line crossing a view touches every 64-pixel tile on its way. So what does not
move is drawn once into a background picture, view by view: the grid, the axes, the view's
title and the dividers. A draw copies that picture in and redraws only the views whose camera
(or grid, theme, labels) changed — orbiting the ISOMETRIC view redraws one quarter's grid,
not four. The onion-skin figures are kept the same way in a second picture over the
background, redrawn only when the ghosts or the background change, so dragging a joint with
onion skin on costs one figure, not seven. Buffers written during a draw are distinct (the background's text and grid never
share a buffer with the live overlays) because llvmpipe waits for queued draws before it
lets a buffer they read be rewritten.
"""

from __future__ import annotations

import moderngl
import numpy as np

from aohm.render import shaders
from aohm.render.camera import VIEW_TITLES
from aohm.render.damage import Content, changed_rects
from aohm.interp.balance import balance
from aohm.interp.check import BALANCE_MARGIN
from aohm.render.envelopes import envelope_pass, release_layer
from aohm.render.geometry import EDGE_DTYPE, VERTEX_DTYPE, FigureGeometry, box_world_vertices, solid_triangles
from aohm.render.overlays import (
    axes_lines,
    balance_lines,
    cursor_lines,
    feasible_mask,
    ground_grid,
    motion_path,
    swivel_lines,
)
from aohm.render.scene import Scene
from aohm.render.text import glyph_atlas
from aohm.render.views import Views

LINE_DTYPE = np.dtype([("a", "<f4", 3), ("b", "<f4", 3), ("corner", "<f4", 2), ("color", "<f4", 4)])
LINE_FORMAT = ("3f 3f 2f 4f", "in_a", "in_b", "in_corner", "in_color")
FIGURE_FORMAT = (
    "1i 3f 3f 1f 3f 3f 1f 2f",
    "in_joint",
    "in_a0",
    "in_a1",
    "in_au",
    "in_b0",
    "in_b1",
    "in_bu",
    "in_corner",
)
#: six vertices (two triangles) per line: (end, side)
LINE_CORNERS = np.array([(0, -1), (0, 1), (1, -1), (1, -1), (0, 1), (1, 1)], np.float32)
POINT_DTYPE = np.dtype([("pos", "<f4", 3), ("color", "<f4", 4), ("size", "<f4")])
INSTANCE_DTYPE = np.dtype([("slot", "<i4"), ("color", "<f4", 4)])
TEXT_DTYPE = np.dtype([("pos", "<f4", 2), ("uv", "<f4", 2), ("color", "<f4", 4)])

FIGURE_WIDTH = 1.6  # line widths in pixels
ONION_WIDTH = 1.2
GRID_WIDTH = 1.0
OVERLAY_WIDTH = 2.0
JOINT_SIZE = 6.0
SELECTED_SIZE = 11.0


def _replaced(old, new):
    """``new`` in place of the vertex array ``old``, which is released (a stream that grew has
    a new buffer size, so its vertex arrays are made again)."""
    if old is not None:
        old.release()
    return new


def _gl_matrix(m: np.ndarray) -> bytes:
    return np.ascontiguousarray(m.T, np.float32).tobytes()  # GLSL wants column-major


class _Stream:
    """A vertex buffer rewritten every draw, grown by doubling."""

    def __init__(self, ctx, dtype, capacity=256):
        self.ctx, self.dtype = ctx, dtype
        self.capacity = capacity
        self.buffer = ctx.buffer(reserve=capacity * dtype.itemsize, dynamic=True)

    def write(self, records: np.ndarray) -> bool:
        """Returns True when the buffer had to grow (vertex arrays must then be rebuilt)."""
        grew = False
        if len(records) > self.capacity:
            while self.capacity < len(records):
                self.capacity *= 2
            self.buffer.orphan(self.capacity * self.dtype.itemsize)
            grew = True
        if len(records):
            self.buffer.write(np.ascontiguousarray(records, self.dtype).tobytes())
        return grew


class FigureRenderer:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        info = ctx.info
        self._renderer_name = f"{info.get('GL_RENDERER', 'unknown')}, OpenGL {info.get('GL_VERSION', '?')}"
        self.figure_prog = ctx.program(vertex_shader=shaders.FIGURE_VERTEX, fragment_shader=shaders.WIDE_LINE_FRAGMENT)
        self.line_prog = ctx.program(vertex_shader=shaders.LINE_VERTEX, fragment_shader=shaders.WIDE_LINE_FRAGMENT)
        self.point_prog = ctx.program(vertex_shader=shaders.POINT_VERTEX, fragment_shader=shaders.POINT_FRAGMENT)
        self.text_prog = ctx.program(vertex_shader=shaders.TEXT_VERTEX, fragment_shader=shaders.TEXT_FRAGMENT)
        self.solid_prog = ctx.program(vertex_shader=shaders.SOLID_VERTEX, fragment_shader=shaders.SOLID_FRAGMENT)
        self._solid_vbo = self._solid_ibo = self._solid_vao = None
        self.lines = _Stream(ctx, LINE_DTYPE, 1024)
        self.bg_lines = _Stream(ctx, LINE_DTYPE, 1024)  # the grid and axes: rewritten only when they change
        self.bg_text = _Stream(ctx, TEXT_DTYPE, 512)  # view titles and dividers of the background
        self.points = _Stream(ctx, POINT_DTYPE, 256)
        self.instances = _Stream(ctx, INSTANCE_DTYPE, 16)  # onion-skin figures
        self.current_instance = ctx.buffer(reserve=INSTANCE_DTYPE.itemsize, dynamic=True)
        self.text = _Stream(ctx, TEXT_DTYPE, 512)
        self.line_vao = ctx.vertex_array(self.line_prog, [(self.lines.buffer, *LINE_FORMAT)])
        self.bg_line_vao = ctx.vertex_array(self.line_prog, [(self.bg_lines.buffer, *LINE_FORMAT)])
        self._bg_fbo = None
        self._bg_colour = None
        self._bg_canvas = None  # (width, height, theme, layout) the background was drawn for
        self._bg_ports: dict = {}  # view name -> what its quarter of the background shows
        self._bg_grid_key = None
        self._bg_groups: list = []
        self._bg_version = 0  # counts redraws, so the onion-skin layer knows it is stale
        self._onion_fbo = None
        self._onion_colour = None
        self._onion_key = None
        self._onion_version = 0  # counts redraws of the onion-skin picture
        self._content = None  # what the last partial draw showed (aohm.render.damage)
        self.point_vao = self._point_vao()
        self._atlas_texture()
        self.text_vao = self._text_vao(self.text)
        self.bg_text_vao = self._text_vao(self.bg_text)
        self._skeleton = None
        self._geometry_version = 0
        self._figure_vao = None
        self._figure_vbo = None
        self._figure_ibo = None
        self._current_vao = None
        self._joint_tex = None
        self._tex_shape = (0, 0)

    @property
    def renderer_name(self) -> str:
        return self._renderer_name

    # --- static resources ------------------------------------------------------------------
    def _atlas_texture(self) -> None:
        atlas = glyph_atlas()
        img = np.full((4, 4), 255, np.uint8) if atlas is None else atlas.image
        h, w = img.shape
        self.atlas = atlas
        self._solid_uv = (0.5, 0.5) if atlas is None else atlas.solid_uv
        self.atlas_tex = self.ctx.texture((w, h), 1, np.ascontiguousarray(img).tobytes(), alignment=1)
        self.atlas_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)

    def _use_skeleton(self, skeleton) -> None:
        if skeleton is self._skeleton:
            return
        geo = FigureGeometry(skeleton)
        self.geometry = geo
        if self._figure_vao is not None:
            self._figure_vao.release()
            self._current_vao.release()
            self._figure_vbo.release()
            self._figure_ibo.release()
            self._figure_vao = self._current_vao = None
        self._build_solid(geo)
        quads, tris = geo.edge_quads()
        if not len(tris):  # a figure of bare points (no segment has a length): joints only
            quads, tris = np.zeros(4, EDGE_DTYPE), np.zeros(6, np.int32)
        self._figure_vbo = self.ctx.buffer(np.ascontiguousarray(quads, EDGE_DTYPE).tobytes())
        self._figure_ibo = self.ctx.buffer(tris.tobytes())
        self._build_figure_vao()
        self._skeleton = skeleton
        self._geometry_version += 1

    def _build_solid(self, geo) -> None:
        """The boxes' faces for the shaded solid mode: static, like the wire-frame's edges."""
        for obj in (self._solid_vao, self._solid_vbo, self._solid_ibo):
            if obj is not None:
                obj.release()
        self._solid_vao = self._solid_vbo = self._solid_ibo = None
        tris = solid_triangles(geo)
        if not len(tris):
            return
        self._solid_vbo = self.ctx.buffer(np.ascontiguousarray(geo.vertices, VERTEX_DTYPE).tobytes())
        self._solid_ibo = self.ctx.buffer(tris.tobytes())
        self._solid_vao = self.ctx.vertex_array(
            self.solid_prog,
            [
                (self._solid_vbo, "1i 3f 3f 1f", "in_joint", "in_c0", "in_c1", "in_u"),
                (self.current_instance, "1i 4f/i", "in_slot", "in_color"),
            ],
            index_buffer=self._solid_ibo,
            index_element_size=4,
        )

    def _draw_solid(self, fbo, gl_vp, mvp, camera, xray: bool) -> None:
        """The current figure as lit boxes; X-ray: see-through, no hidden faces."""
        if self._solid_vao is None:
            return
        ctx, sp = self.ctx, self.solid_prog
        r, u, b = camera.basis()
        light = -0.35 * np.asarray(r) + 0.45 * np.asarray(u) + 0.8 * np.asarray(b)
        sp["mvp"].write(mvp)
        sp["light"].value = tuple(float(x) for x in light / np.linalg.norm(light))
        sp["alpha"].value = 0.3 if xray else 1.0
        if "joints" in sp:
            sp["joints"].value = 0
        if xray:
            self._solid_vao.render(moderngl.TRIANGLES)
            return
        ctx.enable(moderngl.DEPTH_TEST)  # the depth was cleared before the picture was copied in
        self._solid_vao.render(moderngl.TRIANGLES)
        ctx.disable(moderngl.DEPTH_TEST)

    def _build_figure_vao(self) -> None:
        def vao(instances):
            return self.ctx.vertex_array(
                self.figure_prog,
                [(self._figure_vbo, *FIGURE_FORMAT), (instances, "1i 4f/i", "in_slot", "in_color")],
                index_buffer=self._figure_ibo,
                index_element_size=4,
            )

        self._figure_vao = _replaced(self._figure_vao, vao(self.instances.buffer))
        self._current_vao = _replaced(self._current_vao, vao(self.current_instance))

    def _upload_matrices(self, mats: np.ndarray) -> None:
        k, j = mats.shape[:2]
        if self._joint_tex is None or self._tex_shape[0] != 3 * j or self._tex_shape[1] < k:
            if self._joint_tex is not None:
                self._joint_tex.release()
            rows = max(k, 16)
            self._joint_tex = self.ctx.texture((3 * j, rows), 4, dtype="f4")
            self._joint_tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._tex_shape = (3 * j, rows)
        self._joint_tex.write(np.ascontiguousarray(mats, np.float32).tobytes(), viewport=(0, 0, 3 * j, k))

    def _point_vao(self):
        return self.ctx.vertex_array(
            self.point_prog, [(self.points.buffer, "3f 4f 1f", "in_pos", "in_color", "in_size")]
        )

    def _text_vao(self, stream):
        return self.ctx.vertex_array(self.text_prog, [(stream.buffer, "2f 2f 4f", "in_pos", "in_uv", "in_color")])

    # --- one picture -----------------------------------------------------------------------
    def draw(self, scene: Scene, views: Views, width: int, height: int, framebuffer=None, partial: bool = False):
        """Draw the scene into ``framebuffer`` (default the screen). ``partial``: the
        framebuffer still holds this renderer's last picture (partial or not), and only what
        changed since is redrawn (:mod:`aohm.render.damage`); returns the GL rectangles (x, y, w, h; rows from
        the bottom) drawn, or None when the whole picture was."""
        ctx = self.ctx
        fbo = framebuffer or ctx.screen
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND | moderngl.PROGRAM_POINT_SIZE)
        # keep destination alpha at 1 so Qt composites an opaque widget
        ctx.blend_func = (moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA, moderngl.ONE, moderngl.ONE)
        # each view's matrix once per draw, shared by every program and pass
        matrices = [
            (n, vp, views.cameras[n].matrix(vp[2] / vp[3]))
            for n, vp in views.viewports(width, height)
            if vp[2] > 0 and vp[3] > 0
        ]
        ports = [(n, vp, _gl_matrix(m), (float(vp[2]), float(vp[3]))) for n, vp, m in matrices]

        self._use_skeleton(scene.skeleton)
        mats, colours = scene.figure_instances()
        self._upload_matrices(mats)
        self._joint_tex.use(0)
        fig, line, point = self.figure_prog, self.line_prog, self.point_prog
        if "joints" in fig:
            fig["joints"].value = 0
        inst = np.zeros(len(mats), INSTANCE_DTYPE)
        inst["slot"] = np.arange(len(mats))
        inst["color"] = colours
        onion = len(mats) - 1  # the current pose is the last figure, drawn on top at full width
        if onion and self.instances.write(inst[:onion]):
            self._build_figure_vao()
        self.current_instance.write(inst[-1:].tobytes())

        self._background(scene, views, ports, width, height)
        picture = self._onion_layer(ports, height, mats[:onion], colours[:onion]) if onion else self._bg_fbo

        groups, line_records, path_lines = self._overlay_lines(scene)
        point_records, path_dots = self._points(scene)
        envelopes = envelope_pass(self, scene)  # reach envelopes, behind the figure
        solid, xray = getattr(scene, "solid", False), getattr(scene, "xray", False)
        content = self._content_of(
            scene,
            fbo,
            ports,
            mats,
            colours,
            line_records,
            path_lines,
            point_records,
            path_dots,
            picture,
            envelopes,
            solid,
            xray,
        )
        rects = None
        if partial:
            gl_ports = [(n, self._gl_rect(vp, height), m) for n, vp, m in matrices]
            rects = changed_rects(self._content, content, gl_ports)
        self._content = content  # what the framebuffer now shows, for the next partial draw
        redo = None if rects is None else dict(rects)

        if self.lines.write(line_records):
            self.line_vao = _replaced(
                self.line_vao, ctx.vertex_array(self.line_prog, [(self.lines.buffer, *LINE_FORMAT)])
            )
        if self.points.write(point_records):
            self.point_vao = _replaced(self.point_vao, self._point_vao())
        ctx.viewport = (0, 0, width, height)
        ctx.scissor = None  # a blit obeys the scissor: the picture is copied whole
        if redo is None:
            if solid:
                fbo.clear(depth=1.0)  # for the solid boxes (the views do not overlap: one clear)
            ctx.copy_framebuffer(fbo, picture)
        else:  # only where something moved: the still picture under it copied in again
            for rect in redo.values():
                if solid:
                    fbo.clear(depth=1.0, viewport=rect)
                ctx.scissor = rect
                ctx.copy_framebuffer(fbo, picture)
            ctx.scissor = None
        fbo.use()

        for name, vp, mvp, size in ports:
            if redo is not None and name not in redo:
                continue
            gl_vp = self._port(vp, height)
            if redo is not None:
                ctx.scissor = redo[name]
            if envelopes:
                envelopes(mvp)
            if solid:
                self._draw_solid(fbo, gl_vp, mvp, views.cameras[name], xray)
            if not solid or xray:  # X-ray keeps the wire-frame edges over the see-through boxes
                fig["mvp"].write(mvp)
                fig["viewport"].value = size
                fig["width"].value = FIGURE_WIDTH
                self._current_vao.render(moderngl.TRIANGLES, instances=1)
            if len(line_records):
                line["mvp"].write(mvp)
                line["viewport"].value = size
                self._draw_lines(self.line_vao, groups)
            if len(point_records):
                point["mvp"].write(mvp)
                self.point_vao.render(moderngl.POINTS, vertices=len(point_records))
        ctx.viewport = (0, 0, width, height)
        ctx.scissor = None
        self._draw_caption(scene, width, height)
        return None if redo is None else list(redo.values())

    def _content_of(
        self,
        scene,
        fbo,
        ports,
        mats,
        colours,
        line_records,
        path_lines,
        point_records,
        path_dots,
        picture,
        envelopes,
        solid,
        xray,
    ) -> Content:
        """What this draw puts over the still picture (:mod:`aohm.render.damage`). The key holds
        what does not move with the pose; anything drawn that is not followed point by point
        (reach envelopes, a caption) makes the key unique, so the next draw is a full one.
        The onion-skin ghosts are in the picture under the figure, but followed like it: the
        picture changes only where a ghost was or is."""
        unique = object() if envelopes is not None or (scene.labels and scene.caption) else None
        underlay = (self._bg_version, picture is self._onion_fbo)
        key = (
            id(fbo),
            fbo.glo,
            fbo.size,
            underlay,
            self._geometry_version,
            tuple(p[:3] for p in ports),
            solid,
            xray,
            line_records[:path_lines].tobytes(),
            point_records[:path_dots].tobytes(),
            unique,
        )
        geo = self.geometry
        current, ghosts = mats[-1], mats[:-1]
        moving = line_records[path_lines:]
        return Content(
            key=key,
            matrices=current.copy(),
            box_points=box_world_vertices(geo, current),
            ghosts=ghosts.tobytes() + colours[:-1].tobytes(),
            ghost_points=box_world_vertices(geo, ghosts).reshape(-1, 3) if len(ghosts) else np.zeros((0, 3)),
            vertex_joint=geo.vertices["joint"],
            dots=point_records[path_dots:].copy(),
            lines=moving.tobytes(),  # each segment's six vertices share its two ends
            line_points=np.concatenate([moving["a"][::6], moving["b"][::6]]),
        )

    @staticmethod
    def _gl_rect(vp, height) -> tuple:
        """A view's rectangle as GL counts it, rows from the bottom."""
        x, y, w, h = vp
        return (x, height - y - h, w, h)

    def _port(self, vp, height) -> tuple:
        """Viewport and scissor on one view."""
        gl_vp = self._gl_rect(vp, height)
        self.ctx.viewport = gl_vp
        self.ctx.scissor = gl_vp
        return gl_vp

    def _draw_lines(self, vao, groups, start: int = 0) -> None:
        first = start
        for count, lw in groups:
            if count:
                self.line_prog["width"].value = lw
                vao.render(moderngl.TRIANGLES, vertices=count, first=first)
            first += count

    # --- onion skin: the film's frames around the current one, kept while they stay put ---------
    def _onion_layer(self, ports, height, mats, colours):
        """The background with the onion-skin figures drawn over it, in a picture of its own.
        Posing (dragging a joint, the live preview of positioning) changes only the current
        pose, so the ghosts — six figures for the default 3 + 3, most of a draw's work — are
        redrawn only when they or the background change (a step, an edit, the camera)."""
        ctx = self.ctx
        key = (self._bg_version, self._geometry_version, mats.shape, mats.tobytes(), colours.tobytes())
        size = self._bg_fbo.size
        if self._onion_fbo is None or self._onion_fbo.size != size:
            if self._onion_fbo is not None:
                self._onion_fbo.release()
                self._onion_colour.release()
            self._onion_colour = ctx.renderbuffer(size, 4)
            self._onion_fbo = ctx.framebuffer(color_attachments=[self._onion_colour])
            self._onion_key = None
        if key != self._onion_key:
            ctx.copy_framebuffer(self._onion_fbo, self._bg_fbo)
            self._onion_fbo.use()
            fig = self.figure_prog
            fig["width"].value = ONION_WIDTH
            for _name, vp, mvp, vsize in ports:
                self._port(vp, height)
                fig["mvp"].write(mvp)
                fig["viewport"].value = vsize
                self._figure_vao.render(moderngl.TRIANGLES, instances=len(mats))
            ctx.viewport = (0, 0, *size)
            ctx.scissor = None  # a blit obeys the scissor: the picture is copied whole
            self._onion_key = key
            self._onion_version += 1
        return self._onion_fbo

    # --- the still background: clear, ground grid, axes, titles --------------------------------
    def _background(self, scene: Scene, views: Views, ports, width, height) -> None:
        """Bring the background picture up to date, view by view (the usual case, posing or
        playing with a still camera, redraws none of it)."""
        ctx = self.ctx
        th = scene.theme
        canvas = (width, height, th, views.layout)
        if self._bg_fbo is None or self._bg_fbo.size != (width, height):
            if self._bg_fbo is not None:
                self._bg_fbo.release()
                self._bg_colour.release()
            self._bg_colour = ctx.renderbuffer((width, height), 4)
            self._bg_fbo = ctx.framebuffer(color_attachments=[self._bg_colour])
            self._bg_canvas = None
        if canvas != self._bg_canvas:
            self._bg_ports = {}
            self._bg_canvas = canvas
        grid_key = self._grid_lines(scene)
        labels = scene.labels and self.atlas is not None
        scale_label = labels and abs(views.scale_percent - 100) > 1e-9
        corner = views.view_at(width - 1, 0, width, height)  # the view the SCALE label sits in
        dirty = []
        for name, vp, mvp, size in ports:
            key = (
                vp,
                mvp,
                grid_key,
                labels,
                views.perspective,
                views.scale_percent if scale_label and corner and corner[0] == name else None,
            )
            if self._bg_ports.get(name) != key:
                dirty.append((name, vp, mvp, size, key))
        if dirty:
            self._draw_background(scene, views, dirty, width, height, labels, scale_label, corner)
            self._bg_version += 1

    def _grid_lines(self, scene: Scene):
        """Keep the grid and axes in their own static buffer, rewritten only when they change;
        returns what they show."""
        th = scene.theme
        root = scene.posed.positions[0]
        # the grid follows the figure in whole metres, so its lines stay put in the world
        centre = tuple(np.round(root[[0, 2]] / 100.0) * 100.0) if scene.grid else None
        key = (th, scene.grid, scene.axes, centre)
        if key != self._bg_grid_key:
            parts = []
            if scene.grid:
                parts.append((ground_grid(th, extent=300.0, centre=centre), GRID_WIDTH))
            if scene.axes:
                parts.append((axes_lines(th), OVERLAY_WIDTH))
            self._bg_groups = [(6 * len(seg), lw) for (seg, _), lw in parts]
            records = [_line_records(seg, col) for (seg, col), _ in parts]
            if self.bg_lines.write(np.concatenate(records) if records else np.zeros(0, LINE_DTYPE)):
                self.bg_line_vao = _replaced(
                    self.bg_line_vao, self.ctx.vertex_array(self.line_prog, [(self.bg_lines.buffer, *LINE_FORMAT)])
                )
            self._bg_grid_key = key
        return key

    def _draw_background(self, scene, views, dirty, width, height, labels, scale_label, corner) -> None:
        """Redraw the quarters of the background whose view changed, each inside its scissor
        (so every pixel, dividers included, is drawn by exactly one view, as in a full redraw)."""
        ctx, th = self.ctx, scene.theme
        # all the text of the views being redrawn goes up in one write, then is drawn per view
        text, spans = [], []
        start = 0
        for name, vp, *_ in dirty:
            rows = self._port_text(scene, views, name, vp, width, height, labels, scale_label, corner)
            text.append(rows)
            spans.append((start, len(rows)))
            start += len(rows)
        rows = np.concatenate(text) if text else np.zeros((0, 8), np.float32)
        if len(rows):
            rec = np.zeros(len(rows), TEXT_DTYPE)
            rec["pos"], rec["uv"], rec["color"] = rows[:, :2], rows[:, 2:4], rows[:, 4:]
            if self.bg_text.write(rec):
                self.bg_text_vao = _replaced(self.bg_text_vao, self._text_vao(self.bg_text))
        self._bg_fbo.use()
        self.atlas_tex.use(1)
        self.text_prog["atlas"].value = 1
        self.text_prog["canvas"].value = (float(width), float(height))
        # every view changed (resize, SCALE, theme): one whole clear, which llvmpipe does far
        # faster than four scissored ones, with the same pixels
        whole = len(dirty) == len(views.viewports(width, height))
        if whole:
            ctx.viewport = (0, 0, width, height)
            ctx.scissor = None
            ctx.clear(*th.background, 1.0)
        for name, vp, mvp, size, key in dirty:
            self._port(vp, height)
            if not whole:
                ctx.clear(*th.background, 1.0)
            if self._bg_groups:
                self.line_prog["mvp"].write(mvp)
                self.line_prog["viewport"].value = size
                self._draw_lines(self.bg_line_vao, self._bg_groups)
            self._bg_ports[name] = key
        # text is placed in canvas pixels, and clipped to its view: a title too long for a
        # small view is cut at the divider rather than left in its neighbour's background
        ctx.viewport = (0, 0, width, height)
        for (_name, vp, *_), (first, count) in zip(dirty, spans):
            if count:
                ctx.scissor = self._gl_rect(vp, height)
                self.bg_text_vao.render(moderngl.TRIANGLES, vertices=count, first=first)
        ctx.scissor = None

    def _port_text(self, scene, views, name, vp, width, height, labels, scale_label, corner) -> np.ndarray:
        """Rows (x, y, u, v, r, g, b, a) of what a view's part of the background writes: the
        dividers of the multi-view (clipped to the view by its scissor), its title and, in
        the top right view, the SCALE label."""
        th = scene.theme
        quads = []
        if views.layout == "quad":
            su = self._solid_uv
            w0, h0 = width // 2, height // 2
            quads.append(_solid_rect(w0 - 0.5, 0, 1.0, height, su, th.divider))
            quads.append(_solid_rect(0, h0 - 0.5, width, 1.0, su, th.divider))
        if labels:
            x, y, w, h = vp
            tag = " (perspective)" if views.perspective else ""
            quads.append(self.atlas.quads(VIEW_TITLES[name] + tag, x + 6, y + 4, th.label))
            if scale_label and corner and corner[0] == name:
                label = f"SCALE {views.scale_percent:g} %"
                quads.append(self.atlas.quads(label, width - self.atlas.width(label) - 8, 4, th.label))
        return np.concatenate(quads) if quads else np.zeros((0, 8), np.float32)

    def _overlay_lines(self, scene: Scene):
        """Lines drawn over the figure, in drawing order: groups (vertex count, width), the
        vertex records and how many of them (the first) are the motion path's."""
        th = scene.theme
        parts = []
        if scene.path_joint is not None and scene.film is not None:
            pts = scene.film_posed.positions[:, scene.path_joint]
            seg, col, *_ = motion_path(pts, scene.film.keys, th)
            parts.append(((seg, col), OVERLAY_WIDTH))
        if scene.swivel is not None:
            parts.append((swivel_lines(scene.swivel, th), OVERLAY_WIDTH + 0.5))
        if scene.cursor is not None:
            parts.append((cursor_lines(th, scene.cursor, scene.cursor_plane), OVERLAY_WIDTH - 0.5))
        if getattr(scene, "balance", False):
            parts.append((_balance_of(scene), OVERLAY_WIDTH))
        handles = getattr(scene, "handles", None)
        if handles is not None and len(handles[0]):  # the view handles of posing (rings, arrows)
            parts.append((handles, OVERLAY_WIDTH + 0.5))
        if getattr(scene, "pin_marks", None) is not None:  # the pins at this frame (aohm.ui.pins_ui)
            parts.append((scene.pin_marks, OVERLAY_WIDTH + 0.5))
        groups = [(6 * len(seg), lw) for (seg, _), lw in parts]
        records = [_line_records(seg, col) for (seg, col), _ in parts]
        path = groups[0][0] if scene.path_joint is not None and scene.film is not None else 0
        return groups, (np.concatenate(records) if records else np.zeros(0, LINE_DTYPE)), path

    def _points(self, scene: Scene) -> tuple[np.ndarray, int]:
        """The dots, in drawing order, and how many of them (the first) are the motion path's."""
        th = scene.theme
        pos = scene.posed.positions
        rec = [np.zeros(len(pos) if getattr(scene, "markers", True) else 0, POINT_DTYPE)]
        if len(rec[0]):
            rec[0]["pos"] = pos
            rec[0]["color"] = th.joint
            rec[0]["size"] = JOINT_SIZE
            many = [j for j in getattr(scene, "selection", ()) if 0 <= j < len(pos)]
            if many:  # the joints selected with the active one: its colour, a size between
                rec[0]["color"][many] = th.selected
                rec[0]["size"][many] = (JOINT_SIZE + SELECTED_SIZE) / 2
            if scene.selected is not None and 0 <= scene.selected < len(pos):
                rec[0]["color"][scene.selected] = th.selected
                rec[0]["size"][scene.selected] = SELECTED_SIZE
        if scene.path_joint is not None and scene.film is not None:
            _, _, dots, dcol, size = motion_path(scene.film_posed.positions[:, scene.path_joint], scene.film.keys, th)
            r = np.zeros(len(dots), POINT_DTYPE)
            r["pos"], r["color"], r["size"] = dots, dcol, size
            rec.insert(0, r)
        path = len(rec[0]) if scene.path_joint is not None and scene.film is not None else 0
        if scene.swivel is not None and scene.swivel.current is not None:
            # where the elbow/knee is now on its circle: a dot in the colour of its arc
            r = np.zeros(1, POINT_DTYPE)
            current = np.array([scene.swivel.current])
            ok = feasible_mask(scene.swivel, current)[0]
            r["pos"] = np.asarray(scene.swivel.points(current), float).reshape(3)
            r["color"], r["size"] = (th.feasible if ok else th.blocked), 8.0
            rec.append(r)
        if scene.cursor is not None:
            r = np.zeros(1, POINT_DTYPE)
            r["pos"], r["color"], r["size"] = scene.cursor, th.cursor, 7.0
            rec.append(r)
        return np.concatenate(rec), path

    def _draw_caption(self, scene: Scene, width: int, height: int) -> None:
        """The caption (e.g. the frame number of an exported film) changes with the frame, so
        it is drawn over the picture, not kept in the background."""
        if not (scene.labels and scene.caption and self.atlas is not None):
            return
        rows = self.atlas.quads(scene.caption, 6, height - self.atlas.cell_h - 4, scene.theme.label)
        rec = np.zeros(len(rows), TEXT_DTYPE)
        rec["pos"], rec["uv"], rec["color"] = rows[:, :2], rows[:, 2:4], rows[:, 4:]
        if self.text.write(rec):
            self.text_vao = _replaced(self.text_vao, self._text_vao(self.text))
        self.atlas_tex.use(1)
        self.text_prog["atlas"].value = 1
        self.text_prog["canvas"].value = (float(width), float(height))
        self.text_vao.render(moderngl.TRIANGLES, vertices=len(rec))

    def release(self) -> None:
        """Free every GL object the renderer made (programs, buffers, vertex arrays, textures,
        framebuffers); the renderer cannot draw afterwards."""
        release_layer(self)
        objects = [
            self._solid_vao,
            self._solid_vbo,
            self._solid_ibo,
            self.solid_prog,
            self._figure_vao,
            self._current_vao,
            self.line_vao,
            self.bg_line_vao,
            self.point_vao,
            self.text_vao,
            self.bg_text_vao,
            self._figure_vbo,
            self._figure_ibo,
            self.current_instance,
            *(st.buffer for st in (self.lines, self.bg_lines, self.bg_text, self.points, self.instances, self.text)),
            self._joint_tex,
            self.atlas_tex,
            self._bg_fbo,
            self._bg_colour,
            self._onion_fbo,
            self._onion_colour,
            self.figure_prog,
            self.line_prog,
            self.point_prog,
            self.text_prog,
        ]
        for obj in objects:
            if obj is not None:
                obj.release()
        self._figure_vao = self._current_vao = self._joint_tex = None
        self._bg_fbo = self._bg_colour = self._onion_fbo = self._onion_colour = None
        self._skeleton = None


def _line_records(seg, col) -> np.ndarray:
    """Six vertices per segment, each with both ends, its corner and the segment's colour."""
    seg = np.asarray(seg, np.float32).reshape(-1, 2, 3)
    n = len(seg)
    rec = np.zeros((n, 6), LINE_DTYPE)
    rec["a"] = seg[:, None, 0]
    rec["b"] = seg[:, None, 1]
    rec["corner"] = LINE_CORNERS[None]
    rec["color"] = np.asarray(col, np.float32)[:, None]
    return rec.reshape(-1)


def _solid_rect(x, y, w, h, uv, colour) -> np.ndarray:
    u, v = uv
    pts = ((x, y), (x + w, y), (x + w, y + h), (x, y), (x + w, y + h), (x, y + h))
    return np.array([(px, py, u, v, *colour) for px, py in pts], np.float32)


def _balance_of(scene: Scene):
    """The balance overlay of the scene's current pose (``aohm.interp.balance``)."""
    b = balance(
        scene.skeleton,
        scene.posed
        if scene.posed.positions.ndim == 3
        else type(scene.posed)(scene.posed.positions[None], scene.posed.rotations[None], scene.posed.effectors[None]),
    )
    return balance_lines(b.com[0], b.polygons[0], float(b.distance[0]), margin=BALANCE_MARGIN)
