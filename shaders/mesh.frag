#version 330 core
// Two-sided Lambert + Blinn-Phong shading under the scene's point lights: a cloth is
// seen from both sides, so the normal is turned towards the viewer on back faces.
in vec3 v_position;
in vec3 v_normal;
in vec3 v_color;
in vec2 v_uv;
uniform sampler2D u_texture;
uniform int u_textured;  // 1: the colour is the texture's, tinted by v_color
uniform vec3 u_eye;
uniform int u_light_count;
uniform vec3 u_light_position[8];
uniform vec3 u_light_color[8];  // colour times intensity
uniform float u_ambient;
uniform float u_shininess;
uniform float u_alpha;  // 1 but for the see-through fluid surface
out vec4 frag_color;
void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    vec3 to_eye = normalize(u_eye - v_position);
    vec3 base = u_textured != 0 ? v_color * texture(u_texture, v_uv).rgb : v_color;
    vec3 c = u_ambient * base;
    for (int i = 0; i < u_light_count; ++i) {
        vec3 l = normalize(u_light_position[i] - v_position);
        float d = max(dot(n, l), 0.0);
        vec3 h = normalize(l + to_eye);
        float s = d > 0.0 ? pow(max(dot(n, h), 0.0), u_shininess) : 0.0;
        c += u_light_color[i] * (d * base + 0.15 * s);
    }
    frag_color = vec4(min(c, vec3(1.0)), u_alpha);
}
