#version 330 core
// Ray-sphere intersection per fragment of the point sprite: the sphere's normal for
// lighting, and its silhouette (fragments off the sphere are discarded). The depth is
// the sprite's, the sphere's nearest point (sphere.vert), so that the depth test runs
// before the shading; spheres overlap as discs at their front depth.
in vec3 v_center_view;
in vec3 v_color;
uniform mat4 u_projection;
uniform float u_radius;
uniform vec2 u_viewport;
uniform int u_light_count;
uniform vec3 u_light_view_position[8];  // in view space
uniform vec3 u_light_color[8];
uniform float u_ambient;
out vec4 frag_color;
void main() {
    // The view ray through this pixel, from the inverse projection.
    vec2 ndc = 2.0 * gl_FragCoord.xy / u_viewport - 1.0;
    vec3 dir = normalize(vec3(ndc.x / u_projection[0][0], ndc.y / u_projection[1][1], -1.0));
    float b = dot(dir, v_center_view);
    float c = dot(v_center_view, v_center_view) - u_radius * u_radius;
    float disc = b * b - c;
    if (disc < 0.0) discard;
    vec3 p = (b - sqrt(disc)) * dir;
    vec3 n = (p - v_center_view) / u_radius;
    vec3 col = u_ambient * v_color;
    for (int i = 0; i < u_light_count; ++i) {
        vec3 l = normalize(u_light_view_position[i] - p);
        float d = max(dot(n, l), 0.0);
        vec3 h = normalize(l - dir);
        float s = d > 0.0 ? pow(max(dot(n, h), 0.0), 40.0) : 0.0;
        col += u_light_color[i] * (d * v_color + 0.3 * s);
    }
    frag_color = vec4(min(col, vec3(1.0)), 1.0);
}
