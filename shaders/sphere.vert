#version 330 core
// Particles (and pinned-vertex markers) as sphere impostors: one point per sphere,
// sized so that the point sprite covers the sphere's projection. The point is moved
// along the view ray to the sphere's nearest point, so the sprite's depth is the
// sphere's front: the fragment shader then writes no depth, and llvmpipe (which tests
// depth late for any shader that writes gl_FragDepth, conservative-depth layouts
// included) can reject hidden fragments before shading them.
layout(location = 0) in vec3 a_center;
layout(location = 1) in vec3 a_color;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_radius;
uniform float u_viewport_height;
uniform float u_sprite_scale;  // margin over the projected diameter (render/impostor_culling.h)
out vec3 v_center_view;
out vec3 v_color;
void main() {
    vec4 c = u_view * vec4(a_center, 1.0);
    v_center_view = c.xyz;
    v_color = a_color;
    float d = length(c.xyz);
    vec3 front = d > u_radius ? c.xyz * (1.0 - u_radius / d) : c.xyz;
    gl_Position = u_projection * vec4(front, 1.0);
    // Projected diameter in pixels: 2 r f / z, f = projection[1][1] * height / 2;
    // a little margin so the silhouette is not clipped by the square.
    float z = max(-c.z, 1e-4);
    gl_PointSize = max(2.0, u_sprite_scale * u_radius * u_projection[1][1] * u_viewport_height / z);
}
