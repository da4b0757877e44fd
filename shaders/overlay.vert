#version 330 core
// The legend: screen-space quads in pixels with a per-vertex colour.
layout(location = 0) in vec2 a_pixel;
layout(location = 1) in vec3 a_color;
uniform vec2 u_viewport;
out vec3 v_color;
void main() {
    v_color = a_color;
    gl_Position = vec4(2.0 * a_pixel / u_viewport - 1.0, 0.0, 1.0);
}
