"""Reach envelopes drawn as translucent point clouds of their shells.

An envelope is fixed in its limb's upper-joint limit frame (``aohm.kinematics.envelope``), so
its points are uploaded once per figure and limb; a draw sends one model matrix per limb (the
frame the limb hangs from, read off the posed figure) and one draw call per view.

``Scene.envelopes`` holds the names of the end joints whose envelopes are shown; the renderer
calls :func:`envelope_pass` once per draw and the returned callable once per view.
"""

from __future__ import annotations

import moderngl
import numpy as np

from aohm.kinematics.envelope import envelope_of

VERTEX = """
#version 330
uniform mat4 mvp;
uniform mat4 model;
uniform float size;
in vec3 in_pos;
void main() {
    gl_Position = mvp * model * vec4(in_pos, 1.0);
    gl_PointSize = size;
}
"""

FRAGMENT = """
#version 330
uniform vec4 color;
out vec4 f_color;
void main() {
    float r = length(gl_PointCoord - vec2(0.5)) * 2.0;
    if (r > 1.0) discard;
    f_color = vec4(color.rgb, color.a * (1.0 - r * r));
}
"""

#: Left limbs bluish, right limbs orange (the figure's left is +X), translucent.
LEFT_COLOUR = (0.35, 0.70, 1.00, 0.40)
RIGHT_COLOUR = (1.00, 0.55, 0.25, 0.40)
POINT_SIZE = 3.5
#: Shell points drawn per limb: software OpenGL (llvmpipe) pays per point, so the drawing takes
#: an even subset of the shell (about 1 ms per view for four views here, ``aohm bench staples``).
DRAW_POINTS = 1200


def limb_colour(skeleton, joint: str) -> tuple[float, float, float, float]:
    x = skeleton.rest_positions[skeleton.joint_index(joint), 0] - skeleton.rest_positions[0, 0]
    return LEFT_COLOUR if x >= 0 else RIGHT_COLOUR


class EnvelopeLayer:
    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.prog = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)
        self._shells: dict = {}  # (id(skeleton), joint) -> (skeleton, buffer, vao, count)

    def _shell(self, skeleton, joint: str):
        key = (id(skeleton), joint)
        got = self._shells.get(key)
        if got is None or got[0] is not skeleton:
            if got is not None:
                got[2].release()
                got[1].release()
            shell = envelope_of(skeleton, joint).shell
            if len(shell) > DRAW_POINTS:  # the shell is ordered by ray: a stride keeps it even
                shell = shell[np.linspace(0, len(shell) - 1, DRAW_POINTS).astype(int)]
            pts = np.ascontiguousarray(shell, np.float32)
            buf = self.ctx.buffer(pts.tobytes())
            vao = self.ctx.vertex_array(self.prog, [(buf, "3f", "in_pos")])
            got = self._shells[key] = (skeleton, buf, vao, len(pts))
        return got

    def prepare(self, scene):
        """What this draw shows: (vao, count, model matrix bytes, colour) per limb."""
        sk, posed = scene.skeleton, scene.posed
        out = []
        for joint in sorted(scene.envelopes):
            if joint not in sk.index:
                continue
            _, _, vao, count = self._shell(sk, joint)
            env = envelope_of(sk, joint)
            u = env.limb.upper
            p = sk.parents[u]
            frame = (posed.rotations[p] if p >= 0 else np.eye(3)) @ sk.limit_frames[u]
            model = np.eye(4)
            model[:3, :3] = frame
            model[:3, 3] = posed.positions[u]
            out.append((vao, count, np.ascontiguousarray(model.T, np.float32).tobytes(), limb_colour(sk, joint)))
        return out

    def draw(self, limbs, mvp: bytes) -> None:
        prog = self.prog
        prog["mvp"].write(mvp)
        prog["size"].value = POINT_SIZE
        for vao, count, model, colour in limbs:
            prog["model"].write(model)
            prog["color"].value = colour
            vao.render(moderngl.POINTS, vertices=count)

    def release(self) -> None:
        for _, buf, vao, _ in self._shells.values():
            vao.release()
            buf.release()
        self._shells.clear()
        self.prog.release()


def envelope_pass(renderer, scene):
    """The per-view drawing of the scene's envelopes for this draw, or None when none is shown
    (the layer is made on first use and kept on the renderer)."""
    if not getattr(scene, "envelopes", None):
        return None
    layer = getattr(renderer, "_envelope_layer", None)
    if layer is None:
        layer = renderer._envelope_layer = EnvelopeLayer(renderer.ctx)
    limbs = layer.prepare(scene)
    return (lambda mvp: layer.draw(limbs, mvp)) if limbs else None


def release_layer(renderer) -> None:
    layer = getattr(renderer, "_envelope_layer", None)
    if layer is not None:
        layer.release()
        renderer._envelope_layer = None
