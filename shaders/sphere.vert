#version 330 core
// Particles (and pinned-vertex markers) as sphere impostors: one point per sphere,
// sized so that the point sprite covers the sphere's projection.
layout(location = 0) in vec3 a_center;
layout(location = 1) in vec3 a_color;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_radius;
uniform float u_viewport_height;
out vec3 v_center_view;
out vec3 v_color;
void main() {
    vec4 c = u_view * vec4(a_center, 1.0);
    v_center_view = c.xyz;
    v_color = a_color;
    gl_Position = u_projection * c;
    // Projected diameter in pixels: 2 r f / z, f = projection[1][1] * height / 2;
    // a little margin so the silhouette is not clipped by the square.
    float z = max(-c.z, 1e-4);
    gl_PointSize = max(2.0, 1.1 * u_radius * u_projection[1][1] * u_viewport_height / z);
}
