"""GLSL sources. Lines of every kind go through one geometry shader that widens each segment
into a screen-space quad with a one-pixel soft edge: antialiased lines of any width without
multisampling, identical on screen (Qt) and off screen (EGL), and deterministic pixel for pixel."""

FIGURE_VERTEX = """
#version 330
// One 3x4 matrix per joint per drawn figure lives in the 'joints' texture (3 texels per joint,
// one row per figure). The box vertices are static: the two end corners c0, c1 of the edge a
// vertex lies on, and its station u along the segment (thesis section 2.2: only the end
// rectangles are transformed, the middle ones interpolated).
uniform sampler2D joints;
uniform mat4 mvp;
in int in_joint;
in vec3 in_c0;
in vec3 in_c1;
in float in_u;
in int in_slot;
in vec4 in_color;
out vec4 v_color;
void main() {
    ivec2 t = ivec2(3 * in_joint, in_slot);
    vec4 r0 = texelFetch(joints, t, 0);
    vec4 r1 = texelFetch(joints, t + ivec2(1, 0), 0);
    vec4 r2 = texelFetch(joints, t + ivec2(2, 0), 0);
    vec4 a = vec4(in_c0, 1.0);
    vec4 b = vec4(in_c1, 1.0);
    vec3 pa = vec3(dot(r0, a), dot(r1, a), dot(r2, a));
    vec3 pb = vec3(dot(r0, b), dot(r1, b), dot(r2, b));
    gl_Position = mvp * vec4(mix(pa, pb, in_u), 1.0);
    v_color = in_color;
}
"""

LINE_VERTEX = """
#version 330
uniform mat4 mvp;
in vec3 in_pos;
in vec4 in_color;
out vec4 v_color;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    v_color = in_color;
}
"""

WIDE_LINE_GEOMETRY = """
#version 330
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 viewport;   // pixels
uniform float width;     // pixels
in vec4 v_color[];
out vec4 g_color;
out float g_across;      // signed distance from the centre line, pixels
void main() {
    vec4 a = gl_in[0].gl_Position;
    vec4 b = gl_in[1].gl_Position;
    const float eps = 1e-5;
    if (a.w < eps && b.w < eps) return;
    // clip against the eye plane so perspective lines that pass behind the eye stay sane
    if (a.w < eps) a = mix(a, b, (eps - a.w) / (b.w - a.w));
    if (b.w < eps) b = mix(b, a, (eps - b.w) / (a.w - b.w));
    vec2 half_vp = viewport * 0.5;
    vec2 sa = a.xy / a.w * half_vp;
    vec2 sb = b.xy / b.w * half_vp;
    vec2 d = sb - sa;
    float len = length(d);
    vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 n = vec2(-dir.y, dir.x);
    float hw = width * 0.5 + 1.0;
    vec2 ext = dir * 0.5;  // half a pixel past each end closes the corners of the boxes
    float za = a.z / a.w, zb = b.z / b.w;
    g_color = v_color[0]; g_across = -hw;
    gl_Position = vec4((sa - ext - n * hw) / half_vp, za, 1.0); EmitVertex();
    g_color = v_color[0]; g_across = hw;
    gl_Position = vec4((sa - ext + n * hw) / half_vp, za, 1.0); EmitVertex();
    g_color = v_color[1]; g_across = -hw;
    gl_Position = vec4((sb + ext - n * hw) / half_vp, zb, 1.0); EmitVertex();
    g_color = v_color[1]; g_across = hw;
    gl_Position = vec4((sb + ext + n * hw) / half_vp, zb, 1.0); EmitVertex();
    EndPrimitive();
}
"""

WIDE_LINE_FRAGMENT = """
#version 330
uniform float width;
in vec4 g_color;
in float g_across;
out vec4 f_color;
void main() {
    float cover = clamp(width * 0.5 + 0.5 - abs(g_across), 0.0, 1.0);
    f_color = vec4(g_color.rgb, g_color.a * cover);
}
"""

POINT_VERTEX = """
#version 330
uniform mat4 mvp;
in vec3 in_pos;
in vec4 in_color;
in float in_size;
out vec4 v_color;
out float v_size;
void main() {
    gl_Position = mvp * vec4(in_pos, 1.0);
    gl_PointSize = in_size + 2.0;
    v_color = in_color;
    v_size = in_size;
}
"""

POINT_FRAGMENT = """
#version 330
in vec4 v_color;
in float v_size;
out vec4 f_color;
void main() {
    float r = length(gl_PointCoord - vec2(0.5)) * (v_size + 2.0);
    float cover = clamp(v_size * 0.5 + 0.5 - r, 0.0, 1.0);
    if (cover <= 0.0) discard;
    f_color = vec4(v_color.rgb, v_color.a * cover);
}
"""

TEXT_VERTEX = """
#version 330
uniform vec2 canvas;   // pixels, origin top-left
in vec2 in_pos;
in vec2 in_uv;
in vec4 in_color;
out vec2 v_uv;
out vec4 v_color;
void main() {
    gl_Position = vec4(in_pos.x / canvas.x * 2.0 - 1.0, 1.0 - in_pos.y / canvas.y * 2.0, 0.0, 1.0);
    v_uv = in_uv;
    v_color = in_color;
}
"""

TEXT_FRAGMENT = """
#version 330
uniform sampler2D atlas;
in vec2 v_uv;
in vec4 v_color;
out vec4 f_color;
void main() {
    f_color = vec4(v_color.rgb, v_color.a * texture(atlas, v_uv).r);
}
"""
