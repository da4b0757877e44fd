#include "render/renderer.h"

#include <epoxy/gl.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "render/impostor_culling.h"
#include "render/legend_font.h"
#include "render/shader_sources.h"
#include "scene/world.h"

namespace tomato::render {

namespace {

constexpr float kPi = 3.14159265358979f;
const Eigen::Vector3f kBackground(0.92f, 0.93f, 0.95f);
const Eigen::Vector3f kClothColor(0.80f, 0.22f, 0.16f);    // a tomato red
const Eigen::Vector3f kSurfaceColor(0.18f, 0.42f, 0.80f);  // water
constexpr float kSurfaceAlpha = 0.6f;
const Eigen::Vector3f kObstacleColor(0.62f, 0.63f, 0.66f);
const Eigen::Vector3f kPlaneColor(0.74f, 0.75f, 0.77f);
const Eigen::Vector3f kPinColor(0.10f, 0.35f, 0.95f);

Eigen::Vector3f toF(const Vec3& v) { return v.cast<float>(); }

// A perceptually ordered blue -> cyan -> green -> yellow -> red ramp for t in [0, 1].
Eigen::Vector3f ramp(float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    static const Eigen::Vector3f stops[] = {{0.15f, 0.25f, 0.85f},
                                            {0.10f, 0.75f, 0.90f},
                                            {0.20f, 0.80f, 0.30f},
                                            {0.95f, 0.85f, 0.15f},
                                            {0.90f, 0.15f, 0.10f}};
    const float s = t * 4.0f;
    const int i = std::min(3, static_cast<int>(s));
    const float f = s - static_cast<float>(i);
    return (1.0f - f) * stops[i] + f * stops[i + 1];
}

Eigen::Matrix4f lookAt(const Vec3& eye, const Vec3& target, const Vec3& up_hint) {
    const Eigen::Vector3f e = toF(eye), f = (toF(target) - e).normalized();
    Eigen::Vector3f up = toF(up_hint);
    if (std::abs(f.dot(up.normalized())) > 0.999f)
        up = std::abs(f.y()) < 0.9f ? Eigen::Vector3f(0, 1, 0) : Eigen::Vector3f(0, 0, 1);
    const Eigen::Vector3f s = f.cross(up).normalized(), u = s.cross(f);
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.block<1, 3>(0, 0) = s.transpose();
    m.block<1, 3>(1, 0) = u.transpose();
    m.block<1, 3>(2, 0) = -f.transpose();
    m(0, 3) = -s.dot(e);
    m(1, 3) = -u.dot(e);
    m(2, 3) = f.dot(e);
    return m;
}

Eigen::Matrix4f perspective(Real fov_degrees, Real aspect, Real n, Real f) {
    const float t = 1.0f / std::tan(static_cast<float>(fov_degrees) * kPi / 360.0f);
    Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
    p(0, 0) = t / static_cast<float>(aspect);
    p(1, 1) = t;
    p(2, 2) = static_cast<float>((f + n) / (n - f));
    p(2, 3) = static_cast<float>(2 * f * n / (n - f));
    p(3, 2) = -1;
    return p;
}

GLuint compile(GLenum type, const char* name) {
    const char* src = shaderSource(name);
    if (!src)
        throw std::runtime_error(std::string("shader ") + name + " is not built into this binary");
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(s, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shader ") + name + " does not compile: " + log);
    }
    return s;
}

GLuint program(const char* vs, const char* fs) {
    GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
    GLuint p = glCreateProgram();
    glAttachShader(p, v);
    glAttachShader(p, f);
    glLinkProgram(p);
    glDeleteShader(v);
    glDeleteShader(f);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetProgramInfoLog(p, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shaders ") + vs + " + " + fs +
                                 " do not link: " + log);
    }
    return p;
}

// Interleaved vertex data of one draw of triangles: position, normal, colour, uv
// (11 floats), and the texture it samples (0: none).
struct Batch {
    std::vector<float> data;
    GLuint texture = 0;
    void add(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
             const Eigen::Vector2f& uv = Eigen::Vector2f::Zero()) {
        data.insert(data.end(), {a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z(),
                                 uv.x(), uv.y()});
    }
};

// Texture coordinates where a surface has none of its own: the two world axes across
// the face's dominant normal axis, one image per metre.
Eigen::Vector2f planarUv(const Vec3& p, const Vec3& n) {
    const Vec3 a = n.cwiseAbs();
    if (a.x() >= a.y() && a.x() >= a.z()) return Eigen::Vector2f(float(p.z()), float(p.y()));
    if (a.y() >= a.z()) return Eigen::Vector2f(float(p.x()), float(p.z()));
    return Eigen::Vector2f(float(p.x()), float(p.y()));
}

// A file's (u, v) as texture coordinates here. Textures are uploaded top row first
// (Impl::texture), so t = 0 is the image's top row, as in RenderMan's st and the RIB
// files (io/rib_writer.h); a mesh file's v = 0 is the image's bottom row (OBJ, PLY).
Eigen::Vector2f fileUv(const std::array<Real, 2>& uv) {
    return Eigen::Vector2f(float(uv[0]), float(1 - uv[1]));
}

// Per-vertex normals: the area-weighted sum of the adjacent faces' normals (the cross
// product's length is twice the area).
void vertexNormals(const Vec3Array& x, const std::vector<std::array<Index, 3>>& tris,
                   std::vector<Eigen::Vector3f>& n) {
    n.assign(x.size(), Eigen::Vector3f::Zero());
    for (const auto& t : tris) {
        const Eigen::Vector3f fn = toF((x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]));
        for (Index i : t) n[i] += fn;
    }
    for (auto& v : n) {
        const float l = v.norm();
        v = l > 0 ? Eigen::Vector3f(v / l) : Eigen::Vector3f(0, 1, 0);
    }
}

}  // namespace

bool View::project(const Vec3& p, int width, int height, double& px, double& py) const {
    const Eigen::Vector4f c =
        projection * view * Eigen::Vector4f(float(p.x()), float(p.y()), float(p.z()), 1.0f);
    if (c.w() <= 0) return false;
    px = (0.5 * (c.x() / c.w()) + 0.5) * width;
    py = (0.5 - 0.5 * (c.y() / c.w())) * height;
    return true;
}

View cameraView(const CameraDesc& camera, Real aspect, Real near_plane, Real far_plane) {
    View v;
    v.view = lookAt(camera.eye, camera.target, camera.up);
    v.projection = perspective(camera.fov, aspect, near_plane, far_plane);
    v.eye = camera.eye;
    return v;
}

View defaultView(const AABB& bounds, Real aspect, Real fov_degrees) {
    AABB b = bounds;
    if (b.empty()) {
        b.expand(Vec3(-0.5, -0.5, -0.5));
        b.expand(Vec3(0.5, 0.5, 0.5));
    }
    const Vec3 c = b.center();
    const Real r = std::max<Real>(0.5 * b.size().norm(), 1e-3);
    // The smaller of the vertical and horizontal half-angles must hold the sphere.
    const Real half_v = fov_degrees * M_PI / 360.0;
    const Real half = std::min(half_v, std::atan(std::tan(half_v) * aspect));
    const Real dist = 1.08 * r / std::sin(half);
    const Vec3 dir = Vec3(0.0, 0.35, 1.0).normalized();
    CameraDesc cam;
    cam.eye = c + dist * dir;
    cam.target = c;
    cam.up = Vec3(0, 1, 0);
    cam.fov = fov_degrees;
    return cameraView(cam, aspect, std::max(dist - 1.5 * r, 1e-3 * dist), dist + 1.5 * r);
}

AABB drawnBounds(const World& world) {
    AABB b;
    for (const auto& c : world.cloths())
        for (const auto& p : c.cloth().positions()) b.expand(p);
    for (const auto& f : world.fluids())
        for (const auto& p : f.fluid->positions()) b.expand(p);
    for (const auto& o : world.obstacles())
        for (const auto& p : o.vertices) b.expand(p);
    return b;
}

struct Renderer::Impl {
    std::unique_ptr<GlContext> context;
    GLuint mesh_program = 0, sphere_program = 0, overlay_program = 0;
    GLuint vao = 0;
    // One vertex buffer per draw of a frame, kept from frame to frame with its size:
    // refilling a buffer in place (glBufferSubData) costs llvmpipe no new allocation,
    // and no buffer is refilled while a draw of the same frame may still read it.
    std::vector<GLuint> vbos;
    std::vector<std::size_t> vbo_bytes;
    std::size_t vbos_used = 0;
    std::vector<std::uint8_t> readback;  // RGBA, bottom row first, kept between frames
    GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0, fbo = 0, color = 0;
    int fbo_w = 0, fbo_h = 0, fbo_samples = -1;
    AABB seen;                               // the union of the drawn bounds so far (default view)
    std::map<std::string, GLuint> textures;  // by resolved path, loaded once

    // The scene's `texture` file as a mipmapped, repeating GL texture. The validation
    // checked that the file exists; one libpng cannot read is an InputError.
    GLuint texture(const std::string& path) {
        if (auto it = textures.find(path); it != textures.end()) return it->second;
        png_image img{};
        img.version = PNG_IMAGE_VERSION;
        if (!png_image_begin_read_from_file(&img, path.c_str()))
            throw InputError("texture '" + path + "' is not a PNG libpng can read (" + img.message +
                             ")");
        img.format = PNG_FORMAT_RGBA;
        std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(img));
        if (!png_image_finish_read(&img, nullptr, px.data(), 0, nullptr)) {
            png_image_free(&img);
            throw InputError("texture '" + path + "' could not be decoded (" + img.message + ")");
        }
        GLuint t = 0;
        glGenTextures(1, &t);
        glBindTexture(GL_TEXTURE_2D, t);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, static_cast<GLsizei>(img.width),
                     static_cast<GLsizei>(img.height), 0, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
        glGenerateMipmap(GL_TEXTURE_2D);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
        textures.emplace(path, t);
        return t;
    }
    View last;
    std::vector<Eigen::Vector3f> normals;

    // Draws a frame into ms_fbo (the body of render and renderToFramebuffer).
    void draw(const World& world, const RenderSettings& s);

    void ensureTargets(int w, int h, int samples) {
        GLint max_samples = 0;
        glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
        samples = std::clamp(samples, 0, static_cast<int>(max_samples));
        if (w == fbo_w && h == fbo_h && samples == fbo_samples) return;
        if (ms_fbo) {
            glDeleteFramebuffers(1, &ms_fbo);
            glDeleteFramebuffers(1, &fbo);
            GLuint rbs[] = {ms_color, ms_depth, color};
            glDeleteRenderbuffers(3, rbs);
        }
        glGenFramebuffers(1, &ms_fbo);
        glGenRenderbuffers(1, &ms_color);
        glGenRenderbuffers(1, &ms_depth);
        glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
        glBindRenderbuffer(GL_RENDERBUFFER, ms_color);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_color);
        glBindRenderbuffer(GL_RENDERBUFFER, ms_depth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, ms_depth);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw std::runtime_error("the multisampled framebuffer is incomplete");
        glGenFramebuffers(1, &fbo);
        glGenRenderbuffers(1, &color);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glBindRenderbuffer(GL_RENDERBUFFER, color);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw std::runtime_error("the resolve framebuffer is incomplete");
        fbo_w = w;
        fbo_h = h;
        fbo_samples = samples;
    }

    void upload(const std::vector<float>& data) {
        if (vbos_used == vbos.size()) {
            vbos.push_back(0);
            vbo_bytes.push_back(0);
            glGenBuffers(1, &vbos.back());
        }
        const std::size_t k = vbos_used++, bytes = data.size() * sizeof(float);
        glBindBuffer(GL_ARRAY_BUFFER, vbos[k]);
        if (bytes <= vbo_bytes[k]) {
            glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data.data());
        } else {
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), data.data(),
                         GL_DYNAMIC_DRAW);
            vbo_bytes[k] = bytes;
        }
    }
    void attributes(std::initializer_list<int> sizes) {
        int stride = 0;
        for (int s : sizes) stride += s;
        int offset = 0, loc = 0;
        for (int l = 0; l < 4; ++l) glDisableVertexAttribArray(l);
        for (int s : sizes) {
            glEnableVertexAttribArray(loc);
            glVertexAttribPointer(
                loc, s, GL_FLOAT, GL_FALSE, stride * sizeof(float),
                reinterpret_cast<void*>(static_cast<std::size_t>(offset) * sizeof(float)));
            offset += s;
            ++loc;
        }
    }

    // The scene's lights (world positions), uploaded as u_light_position, or in view
    // space as u_light_view_position when `view` is given (the impostors shade in view
    // space, and transforming the lights once here saves it per fragment).
    void lights(GLuint prog, const SceneDesc& scene, const AABB& b,
                const Eigen::Matrix4f* view = nullptr) {
        std::vector<Eigen::Vector3f> pos, col;
        for (const auto& l : scene.lights) {
            pos.push_back(toF(l.position));
            col.push_back(toF(l.color * l.intensity));
        }
        if (pos.empty()) {
            // No light in the scene: a key light above, right and in front of the
            // scene, and a dimmer fill from the left, so no side is black.
            const Vec3 c = b.empty() ? Vec3::Zero() : b.center();
            const Real r = std::max<Real>(b.empty() ? 1.0 : 0.5 * b.size().norm(), 0.1);
            // Grazing enough that folds show as shading, dim enough not to saturate.
            pos.push_back(toF(c + r * Vec3(4.0, 5.0, 1.5)));
            col.push_back(Eigen::Vector3f(0.72f, 0.72f, 0.70f));
            pos.push_back(toF(c + r * Vec3(-4.0, 1.0, 2.5)));
            col.push_back(Eigen::Vector3f(0.28f, 0.28f, 0.32f));
        }
        const int n = std::min<int>(8, static_cast<int>(pos.size()));
        if (view)
            for (auto& p : pos) p = (*view * p.homogeneous()).head<3>();
        glUniform1i(glGetUniformLocation(prog, "u_light_count"), n);
        glUniform3fv(
            glGetUniformLocation(prog, view ? "u_light_view_position" : "u_light_position"), n,
            pos[0].data());
        glUniform3fv(glGetUniformLocation(prog, "u_light_color"), n, col[0].data());
        glUniform1f(glGetUniformLocation(prog, "u_ambient"), 0.22f);
    }

    void drawSpheres(const std::vector<float>& data, float radius, const View& v,
                     const SceneDesc& scene, const AABB& b, int w, int h) {
        if (data.empty()) return;
        glUseProgram(sphere_program);
        glUniformMatrix4fv(glGetUniformLocation(sphere_program, "u_view"), 1, GL_FALSE,
                           v.view.data());
        glUniformMatrix4fv(glGetUniformLocation(sphere_program, "u_projection"), 1, GL_FALSE,
                           v.projection.data());
        glUniform1f(glGetUniformLocation(sphere_program, "u_radius"), radius);
        glUniform1f(glGetUniformLocation(sphere_program, "u_sprite_scale"),
                    ImpostorView{}.sprite_scale);
        glUniform1f(glGetUniformLocation(sphere_program, "u_viewport_height"),
                    static_cast<float>(h));
        glUniform2f(glGetUniformLocation(sphere_program, "u_viewport"), static_cast<float>(w),
                    static_cast<float>(h));
        lights(sphere_program, scene, b, &v.view);
        upload(data);
        attributes({3, 3});
        glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(data.size() / 6));
    }
};

Renderer::Renderer(GlBackend backend) : Renderer(GlContext::create(backend)) {}

Renderer::Renderer(CurrentContext) : Renderer(GlContext::adoptCurrent()) {}

Renderer::Renderer(std::unique_ptr<GlContext> context) : impl_(std::make_unique<Impl>()) {
    impl_->context = std::move(context);
    impl_->mesh_program = program("mesh.vert", "mesh.frag");
    impl_->sphere_program = program("sphere.vert", "sphere.frag");
    impl_->overlay_program = program("overlay.vert", "overlay.frag");
    glGenVertexArrays(1, &impl_->vao);
    glBindVertexArray(impl_->vao);
}

Renderer::~Renderer() = default;  // the context's destruction frees every GL object

const View& Renderer::lastView() const { return impl_->last; }

void Renderer::loadTextures(const SceneDesc& scene) {
    impl_->context->makeCurrent();
    for (const auto& c : scene.cloths)
        if (!c.texture.empty()) impl_->texture(resolveScenePath(scene, c.texture));
    for (const auto& o : scene.obstacles)
        if (!o.texture.empty()) impl_->texture(resolveScenePath(scene, o.texture));
}
GlBackend Renderer::backend() const { return impl_->context->backend(); }
std::string Renderer::rendererName() const { return impl_->context->rendererName(); }

void Renderer::Impl::draw(const World& world, const RenderSettings& s) {
    Impl& m = *this;
    // A context shared with a window system (the studio's) may carry an error of its
    // owner's and another vertex array: neither is ours to report or to draw with.
    while (glGetError() != GL_NO_ERROR) {
    }
    glBindVertexArray(m.vao);
    const SceneDesc& scene = world.scene();
    const int w = s.width, h = s.height;
    const Real aspect = static_cast<Real>(w) / h;
    m.ensureTargets(w, h, s.samples);
    m.vbos_used = 0;

    const AABB bounds = drawnBounds(world);
    m.seen.expand(bounds);
    const AABB& frame_bounds = m.seen.empty() ? bounds : m.seen;
    const Real radius =
        std::max<Real>(frame_bounds.empty() ? 1.0 : 0.5 * frame_bounds.size().norm(), 0.05);
    if (s.view) {
        m.last = *s.view;
    } else if (scene.camera) {
        const Real d = (frame_bounds.empty() ? Vec3(Vec3::Zero())
                                             : Vec3(frame_bounds.center() - scene.camera->eye))
                           .norm();
        m.last = cameraView(*scene.camera, aspect, std::max<Real>(1e-3, 0.01 * (d + radius)),
                            10 * (d + radius) + 10);
    } else {
        m.last = defaultView(frame_bounds, aspect);
    }
    const View& v = m.last;
    const Eigen::Matrix4f vp = v.projection * v.view;

    glBindFramebuffer(GL_FRAMEBUFFER, m.ms_fbo);
    glViewport(0, 0, w, h);
    glClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_MULTISAMPLE);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glDisable(GL_CULL_FACE);  // cloths are seen from both sides
    glBindVertexArray(m.vao);

    // ---- triangles: obstacles, planes, cloths; one draw per object (its texture)
    std::vector<Batch> draws;
    auto textureOf = [&](const std::string& file) -> GLuint {
        return file.empty() ? 0 : m.texture(resolveScenePath(scene, file));
    };
    for (const auto& o : world.obstacles()) {
        draws.emplace_back();
        Batch& tris = draws.back();
        for (const auto& d : scene.obstacles)
            if (d.name == o.name) tris.texture = textureOf(d.texture);
        const Eigen::Vector3f tint = tris.texture ? Eigen::Vector3f(1, 1, 1) : kObstacleColor;
        if (o.shape == ObstacleShape::Plane) {
            // A plane is unbounded: a square of twice the scene's size about the point
            // of the plane nearest the scene's centre.
            const Vec3 n = o.normal.normalized();
            const Vec3 c0 = frame_bounds.empty() ? o.point : frame_bounds.center();
            const Vec3 c = c0 - (c0 - o.point).dot(n) * n;
            const Vec3 a =
                (std::abs(n.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)).cross(n).normalized();
            const Vec3 bb = n.cross(a);
            const Real e = 2 * radius;
            const Vec3 q[4] = {c - e * a - e * bb, c + e * a - e * bb, c + e * a + e * bb,
                               c - e * a + e * bb};
            for (int i : {0, 1, 2, 0, 2, 3})
                tris.add(toF(q[i]), toF(n), tris.texture ? tint : kPlaneColor, planarUv(q[i], n));
            continue;
        }
        vertexNormals(o.vertices, o.triangles, m.normals);
        const Vec3 box_center = 0.5 * (o.min + o.max);
        for (std::size_t ti = 0; ti < o.triangles.size(); ++ti) {
            const auto& t = o.triangles[ti];
            const Vec3 fc = (o.vertices[t[0]] + o.vertices[t[1]] + o.vertices[t[2]]) / 3.0;
            // A tank (`box ... inside`) holds what the picture is about: its walls that
            // face the camera are left out, so one looks into it (cutaway).
            if (o.shape == ObstacleShape::Box && o.inside && (fc - box_center).dot(v.eye - fc) > 0)
                continue;
            // Flat faces on a box (its corner normals would round it); smooth elsewhere.
            const Vec3 fn = (o.vertices[t[1]] - o.vertices[t[0]])
                                .cross(o.vertices[t[2]] - o.vertices[t[0]])
                                .normalized();
            for (int k = 0; k < 3; ++k) {
                const Index i = t[k];
                tris.add(toF(o.vertices[i]), o.shape == ObstacleShape::Box ? toF(fn) : m.normals[i],
                         tint,
                         o.hasUvs() ? fileUv(o.corner_uvs[ti][k]) : planarUv(o.vertices[i], fn));
            }
        }
    }
    float max_cloth_speed = 0;
    for (const auto& c : world.cloths())
        for (const auto& u : c.cloth().velocities())
            max_cloth_speed = std::max(max_cloth_speed, float(u.norm()));
    const bool velocity = s.cloth_color == ClothColor::Velocity && !world.cloths().empty();
    Batch pins, vertices;
    float pin_radius = 0;
    for (const auto& c : world.cloths()) {
        draws.emplace_back();
        Batch& tris = draws.back();
        // The velocity mode shows data: it replaces the texture.
        if (!velocity)
            for (const auto& d : scene.cloths)
                if (d.name == c.name()) tris.texture = textureOf(d.texture);
        const auto& x = c.cloth().positions();
        const auto& u = c.cloth().velocities();
        const auto& mesh = c.cloth().mesh();
        vertexNormals(x, c.cloth().triangles(), m.normals);
        if (s.cloth_vertices)
            for (std::size_t i = 0; i < x.size(); ++i) {
                const Eigen::Vector3f q = toF(x[i]);
                const Eigen::Vector3f col =
                    velocity
                        ? ramp(max_cloth_speed > 0 ? float(u[i].norm()) / max_cloth_speed : 0.0f)
                        : kClothColor;
                vertices.data.insert(vertices.data.end(),
                                     {q.x(), q.y(), q.z(), col.x(), col.y(), col.z()});
            }
        for (std::size_t ti = 0; !s.cloth_vertices && ti < c.cloth().triangles().size(); ++ti) {
            const auto& t = c.cloth().triangles()[ti];
            const Vec3 fn = (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
            for (int k = 0; k < 3; ++k) {
                const Index i = t[k];
                const Eigen::Vector3f col =
                    velocity
                        ? ramp(max_cloth_speed > 0 ? float(u[i].norm()) / max_cloth_speed : 0.0f)
                        : (tris.texture ? Eigen::Vector3f(1, 1, 1) : kClothColor);
                // A grid carries the whole image once, from its first vertex to its last;
                // an imported mesh uses its file's UVs, or planar ones if it has none.
                const Eigen::Vector2f uv =
                    mesh.isGrid()
                        ? Eigen::Vector2f(float(i % mesh.grid_nx) / float(mesh.grid_nx - 1),
                                          float(i / mesh.grid_nx) / float(mesh.grid_ny - 1))
                    : mesh.hasUvs() ? fileUv(mesh.corner_uvs[ti][k])
                                    : planarUv(mesh.rest[i], fn);
                tris.add(toF(x[i]), m.normals[i], col, uv);
            }
        }
        // Pinned vertices: spheres of a little more than half the mean edge.
        double edge = 0;
        for (const auto& t : c.cloth().triangles()) edge += (x[t[1]] - x[t[0]]).norm();
        edge /= std::max<std::size_t>(1, c.cloth().triangles().size());
        pin_radius = std::max(pin_radius, static_cast<float>(std::max(0.6 * edge, 0.004 * radius)));
        for (Index p : c.cloth().pinned()) {
            const Eigen::Vector3f q = toF(x[p]);
            pins.data.insert(pins.data.end(),
                             {q.x(), q.y(), q.z(), kPinColor.x(), kPinColor.y(), kPinColor.z()});
        }
    }
    // The fluid surface (output { surface }), drawn last and see-through, so that what
    // the liquid covers (a cloth under water) still shows; its particles are not drawn.
    Batch surface_tris;
    const surface::SurfaceMesh* shown_surface = s.surface ? s.surface : world.surfaceMesh();
    if (const surface::SurfaceMesh* sm = shown_surface)
        for (const auto& t : sm->triangles)
            for (Index i : t)
                surface_tris.add(toF(sm->positions[std::size_t(i)]),
                                 toF(sm->normals[std::size_t(i)]), kSurfaceColor);
    glUseProgram(m.mesh_program);
    glUniformMatrix4fv(glGetUniformLocation(m.mesh_program, "u_view_projection"), 1, GL_FALSE,
                       vp.data());
    const Eigen::Vector3f eye = toF(v.eye);
    glUniform3fv(glGetUniformLocation(m.mesh_program, "u_eye"), 1, eye.data());
    glUniform1f(glGetUniformLocation(m.mesh_program, "u_shininess"), 24.0f);
    glUniform1i(glGetUniformLocation(m.mesh_program, "u_texture"), 0);
    glUniform1f(glGetUniformLocation(m.mesh_program, "u_alpha"), 1.0f);
    m.lights(m.mesh_program, scene, frame_bounds);
    glActiveTexture(GL_TEXTURE0);
    if (s.wireframe) glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    for (const Batch& tris : draws) {
        if (tris.data.empty()) continue;
        glUniform1i(glGetUniformLocation(m.mesh_program, "u_textured"), tris.texture ? 1 : 0);
        glBindTexture(GL_TEXTURE_2D, tris.texture);
        m.upload(tris.data);
        m.attributes({3, 3, 3, 2});
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(tris.data.size() / 11));
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);  // the impostors are filled quads
    m.drawSpheres(pins.data, pin_radius, v, scene, frame_bounds, w, h);
    // Cloth vertices: spheres of a third of the mean edge, so neighbours stay apart.
    m.drawSpheres(vertices.data, pin_radius / 1.8f, v, scene, frame_bounds, w, h);
    if (s.wireframe) glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    if (!surface_tris.data.empty()) {
        // Alpha blending without depth writes: unsorted, so the surface's own layers blend
        // in draw order, which a single sheet of liquid barely shows. The frame's alpha
        // stays 1 (the PNG is opaque).
        glUseProgram(m.mesh_program);
        glUniform1i(glGetUniformLocation(m.mesh_program, "u_textured"), 0);
        glUniform1f(glGetUniformLocation(m.mesh_program, "u_alpha"), kSurfaceAlpha);
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
        glDepthMask(GL_FALSE);
        m.upload(surface_tris.data);
        m.attributes({3, 3, 3, 2});
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(surface_tris.data.size() / 11));
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
        glUniform1f(glGetUniformLocation(m.mesh_program, "u_alpha"), 1.0f);
    }
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);

    // ---- fluids: one impostor per particle
    float lo = 0, hi = 0;
    bool any_particles = false;
    // With a fluid surface, the liquid is the surface: no particles, no legend for them.
    static const std::vector<World::FluidObject> kNone;
    const auto& particle_fluids = shown_surface ? kNone : world.fluids();
    for (const auto& f : particle_fluids) {
        const auto& fl = *f.fluid;
        const Index n = fl.particleCount();
        if (n == 0) continue;
        std::vector<float> value(n);
        for (Index i = 0; i < n; ++i) {
            switch (s.particle_color) {
                case ParticleColor::Speed:
                    value[i] = float(fl.velocities()[i].norm());
                    break;
                case ParticleColor::Density:
                    value[i] = float(fl.densities()[i]);
                    break;
                case ParticleColor::Pressure:
                    value[i] = float(fl.pressures()[i]);
                    break;
            }
        }
        const auto [mn, mx] = std::minmax_element(value.begin(), value.end());
        // Speed is shown from 0, so a fluid at rest is all blue; density and pressure
        // over the range this frame holds.
        const float a = s.particle_color == ParticleColor::Speed ? 0.0f : *mn;
        if (!any_particles) lo = a, hi = *mx;
        lo = std::min(lo, a);
        hi = std::max(hi, *mx);
        any_particles = true;
    }
    for (const auto& f : particle_fluids) {
        const auto& fl = *f.fluid;
        const Index n = fl.particleCount();
        if (n == 0) continue;
        std::vector<float> data;
        data.reserve(6 * static_cast<std::size_t>(n));
        // The radius of the sphere of a particle's volume m / rho0 would leave gaps
        // between neighbours; half the spacing (cube root of the volume) closes them.
        const float r = 0.5f * std::cbrt(float(fl.particleMass() / fl.settings().rest_density));
        ImpostorView iv;
        iv.view = v.view;
        iv.projection = v.projection;
        iv.width = w;
        iv.height = h;
        for (Index i : visibleImpostors(fl.positions(), r, iv)) {
            float val = 0;
            switch (s.particle_color) {
                case ParticleColor::Speed:
                    val = float(fl.velocities()[i].norm());
                    break;
                case ParticleColor::Density:
                    val = float(fl.densities()[i]);
                    break;
                case ParticleColor::Pressure:
                    val = float(fl.pressures()[i]);
                    break;
            }
            const Eigen::Vector3f col = ramp(hi > lo ? (val - lo) / (hi - lo) : 0.0f);
            const Eigen::Vector3f q = toF(fl.positions()[i]);
            data.insert(data.end(), {q.x(), q.y(), q.z(), col.x(), col.y(), col.z()});
        }
        m.drawSpheres(data, r, v, scene, frame_bounds, w, h);
    }

    // ---- legend: a colour bar with its range, for the modes that colour by value
    const bool legend_particles = any_particles;
    if (s.legend && (velocity || legend_particles)) {
        const char* what = legend_particles
                               ? (s.particle_color == ParticleColor::Speed     ? "speed m/s"
                                  : s.particle_color == ParticleColor::Density ? "density kg/m3"
                                                                               : "pressure Pa")
                               : "cloth speed m/s";
        const float a = legend_particles ? lo : 0.0f, b = legend_particles ? hi : max_cloth_speed;
        std::vector<float> quads;
        drawLegend(quads, w, h, what, a, b, [](float t) { return ramp(t); });
        glDisable(GL_DEPTH_TEST);
        glUseProgram(m.overlay_program);
        glUniform2f(glGetUniformLocation(m.overlay_program, "u_viewport"), float(w), float(h));
        m.upload(quads);
        m.attributes({2, 3});
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(quads.size() / 5));
        glEnable(GL_DEPTH_TEST);
    }
}

Image Renderer::render(const World& world, const RenderSettings& s) {
    Impl& m = *impl_;
    m.context->makeCurrent();
    m.draw(world, s);
    const int w = s.width, h = s.height;
    // ---- resolve the samples and read back, bottom row first in GL
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
    std::vector<std::uint8_t>& rgba = m.readback;
    rgba.resize(static_cast<std::size_t>(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    if (const GLenum e = glGetError(); e != GL_NO_ERROR)
        throw std::runtime_error("OpenGL error " + std::to_string(e) + " while rendering a frame");
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.resize(static_cast<std::size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y) {
        const std::uint8_t* src = rgba.data() + 4 * static_cast<std::size_t>(h - 1 - y) * w;
        std::uint8_t* dst = img.rgb.data() + 3 * static_cast<std::size_t>(y) * w;
        for (int x = 0; x < w; ++x, src += 4, dst += 3) {
            dst[0] = src[0];
            dst[1] = src[1];
            dst[2] = src[2];
        }
    }
    return img;
}

void Renderer::renderToFramebuffer(const World& world, const RenderSettings& s,
                                   unsigned framebuffer) {
    Impl& m = *impl_;
    m.context->makeCurrent();
    m.draw(world, s);
    // Resolve the samples straight into the caller's framebuffer, which stays bound.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
    glBlitFramebuffer(0, 0, s.width, s.height, 0, 0, s.width, s.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glBindVertexArray(0);
    glUseProgram(0);
    if (const GLenum e = glGetError(); e != GL_NO_ERROR)
        throw std::runtime_error("OpenGL error " + std::to_string(e) + " while rendering a frame");
}

namespace {
void pngWrite(png_structp png, png_bytep data, png_size_t n) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
    out->insert(out->end(), data, data + n);
}
void pngFlush(png_structp) {}
}  // namespace

std::vector<std::uint8_t> encodePng(const Image& image) {
    std::vector<std::uint8_t> out;
    out.reserve(image.rgb.size() / 8);  // rendered frames compress about 20 times
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        throw std::runtime_error("libpng: out of memory");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw std::runtime_error("libpng could not encode a frame");
    }
    png_set_write_fn(png, &out, pngWrite, pngFlush);
    png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // Fast compression: a frame is written every simulated frame. libpng's default
    // adaptive filtering tries all five filters on every row, which costs four times
    // the deflate at level 1 on a 1920x1080 frame; rendered frames are mostly flat
    // colour, which deflate compresses as well unfiltered (docs/benchmarks.md, Render).
    png_set_compression_level(png, 1);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y)
        png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return out;
}

}  // namespace tomato::render
