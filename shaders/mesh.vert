#version 330 core
// Cloths and obstacles: world-space positions and per-vertex normals, and a per-vertex
// colour (the velocity mode, thesis fig. 4.4, or the object's base colour).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
layout(location = 3) in vec2 a_uv;  // texture coordinates (scene `texture`)
uniform mat4 u_view_projection;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_color;
out vec2 v_uv;
void main() {
    v_position = a_position;
    v_normal = a_normal;
    v_color = a_color;
    v_uv = a_uv;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
