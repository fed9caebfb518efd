"""GLSL sources.

Lines of every kind are drawn as thin screen-space quads that the vertex shader builds: each
line is two triangles whose four corners know both ends of the line, so the shader projects
both, offsets its corner sideways by half the width and leaves a one-pixel soft edge for the
fragment shader. That gives antialiased lines of any width without multisampling or geometry
shaders (slow on llvmpipe), identical on screen (Qt) and off screen (EGL), and deterministic
pixel for pixel.
"""

WIDE_LINE = """
uniform mat4 mvp;
uniform vec2 viewport;   // pixels
uniform float width;     // pixels
out float v_across;      // signed distance from the centre line, pixels
// corner.x: 0 at end a, 1 at end b; corner.y: -1 or +1, the side of the line
vec4 wide_line(vec3 pa, vec3 pb, vec2 corner) {
    vec4 a = mvp * vec4(pa, 1.0);
    vec4 b = mvp * vec4(pb, 1.0);
    const float eps = 1e-5;
    if (a.w < eps && b.w < eps) return vec4(0.0, 0.0, 2.0, 1.0);  // behind the eye: clipped
    // cut at the eye plane so perspective lines that pass behind the eye stay sane
    if (a.w < eps) a = mix(a, b, (eps - a.w) / (b.w - a.w));
    if (b.w < eps) b = mix(b, a, (eps - b.w) / (a.w - b.w));
    vec2 hv = viewport * 0.5;
    vec2 sa = a.xy / a.w * hv;
    vec2 sb = b.xy / b.w * hv;
    vec2 d = sb - sa;
    float len = length(d);
    vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 n = vec2(-dir.y, dir.x);
    float hw = width * 0.5 + 0.5;  // where the coverage ramp of the fragment shader ends
    // half a pixel past each end closes the corners of the boxes
    vec2 s = corner.x < 0.5 ? sa - dir * 0.5 : sb + dir * 0.5;
    float z = corner.x < 0.5 ? a.z / a.w : b.z / b.w;
    v_across = hw * corner.y;
    return vec4((s + n * hw * corner.y) / hv, z, 1.0);
}
"""

FIGURE_VERTEX = (
    """
#version 330
// One 3x4 matrix per joint per drawn figure lives in the 'joints' texture (3 texels per joint,
// one row per figure). The box geometry is static: each vertex knows the edge it belongs to,
// as the joint and, for both ends of the edge, the two end-rectangle corners c0, c1 it lies
// between and its station u along the segment (thesis section 2.2: only the end rectangles
// are transformed, the middle ones interpolated).
uniform sampler2D joints;
in int in_joint;
in vec3 in_a0; in vec3 in_a1; in float in_au;
in vec3 in_b0; in vec3 in_b1; in float in_bu;
in vec2 in_corner;
in int in_slot;
in vec4 in_color;
out vec4 v_color;
"""
    + WIDE_LINE
    + """
vec3 place(vec4 r0, vec4 r1, vec4 r2, vec3 c0, vec3 c1, float u) {
    vec4 a = vec4(c0, 1.0);
    vec4 b = vec4(c1, 1.0);
    vec3 pa = vec3(dot(r0, a), dot(r1, a), dot(r2, a));
    vec3 pb = vec3(dot(r0, b), dot(r1, b), dot(r2, b));
    return mix(pa, pb, u);
}
void main() {
    ivec2 t = ivec2(3 * in_joint, in_slot);
    vec4 r0 = texelFetch(joints, t, 0);
    vec4 r1 = texelFetch(joints, t + ivec2(1, 0), 0);
    vec4 r2 = texelFetch(joints, t + ivec2(2, 0), 0);
    gl_Position = wide_line(place(r0, r1, r2, in_a0, in_a1, in_au),
                            place(r0, r1, r2, in_b0, in_b1, in_bu), in_corner);
    v_color = in_color;
}
"""
)

LINE_VERTEX = (
    """
#version 330
in vec3 in_a;
in vec3 in_b;
in vec2 in_corner;
in vec4 in_color;
out vec4 v_color;
"""
    + WIDE_LINE
    + """
void main() {
    gl_Position = wide_line(in_a, in_b, in_corner);
    v_color = in_color;
}
"""
)

WIDE_LINE_FRAGMENT = """
#version 330
uniform float width;
in vec4 v_color;
in float v_across;
out vec4 f_color;
void main() {
    float cover = clamp(width * 0.5 + 0.5 - abs(v_across), 0.0, 1.0);
    f_color = vec4(v_color.rgb, v_color.a * cover);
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

#: The shaded solid mode (as Blender's solid view): the boxes' faces, placed like the
#: wire-frame's corners, lit by a light from the viewer's upper left; the face normal comes
#: from the screen-space derivatives of the position, so the static geometry needs none.
SOLID_VERTEX = """
#version 330
uniform sampler2D joints;
uniform mat4 mvp;
in int in_joint;
in vec3 in_c0; in vec3 in_c1; in float in_u;
in int in_slot;
in vec4 in_color;
out vec4 v_color;
out vec3 v_world;
void main() {
    ivec2 t = ivec2(3 * in_joint, in_slot);
    vec4 r0 = texelFetch(joints, t, 0);
    vec4 r1 = texelFetch(joints, t + ivec2(1, 0), 0);
    vec4 r2 = texelFetch(joints, t + ivec2(2, 0), 0);
    vec4 a = vec4(in_c0, 1.0);
    vec4 b = vec4(in_c1, 1.0);
    vec3 p = mix(vec3(dot(r0, a), dot(r1, a), dot(r2, a)), vec3(dot(r0, b), dot(r1, b), dot(r2, b)), in_u);
    v_world = p;
    v_color = in_color;
    gl_Position = mvp * vec4(p, 1.0);
}
"""

SOLID_FRAGMENT = """
#version 330
uniform vec3 light;     // towards the light, world
uniform float alpha;    // 1 solid; less for X-ray
in vec4 v_color;
in vec3 v_world;
out vec4 f_color;
void main() {
    vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
    float shade = 0.35 + 0.65 * abs(dot(n, light));
    f_color = vec4(v_color.rgb * shade, alpha);
}
"""
