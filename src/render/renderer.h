#pragma once
// The OpenGL renderer of `tomato run --png` (docs/rendering.md): draws a World's cloths,
// fluids and obstacles off-screen (gl_context.h) into a multisampled framebuffer,
// resolves it and reads the pixels back. One renderer serves the command line and,
// later, the studio's viewport.
//   - Cloths: per-vertex normals, two-sided lighting; optionally coloured by speed
//     (the thesis' fig. 4.4 shows a cloth's velocities as colours); pinned vertices
//     marked with small blue spheres; a texture over grid UVs or a mesh's own UVs.
//   - Fluids: particles as ray-cast sphere impostors coloured by speed, density or
//     pressure, with a legend (a colour bar and its range); hidden particles are left
//     out before drawing (impostor_culling.h).
//   - Obstacles: box, sphere and mesh triangles as they are; a plane as a finite quad.
//   - Camera and lights from the scene; without a camera block a default view frames
//     the scene's bounds (defaultView).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/aabb.h"
#include "render/gl_context.h"
#include "scene/scene_desc.h"
#include "surface/marching_cubes.h"

namespace tomato {
class World;
}

namespace tomato::render {

// An 8-bit RGB image, top row first (as PNG stores it).
struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3
    const std::uint8_t* pixel(int x, int y) const {
        return &rgb[3 * (static_cast<std::size_t>(y) * width + x)];
    }
    bool operator==(const Image&) const = default;
};

// A camera as matrices (column-major, OpenGL conventions).
struct View {
    Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
    Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();
    Vec3 eye = Vec3::Zero();
    // Pixel coordinates (x right, y down, as in Image) of a world point, and whether it
    // lies in front of the camera.
    bool project(const Vec3& p, int width, int height, double& px, double& py) const;
};

View cameraView(const CameraDesc& camera, Real aspect, Real near_plane, Real far_plane);
// Looks at the bounds' centre from the front and above (+z, +y), far enough that the
// bounding sphere fits the smaller of the two fields of view.
View defaultView(const AABB& bounds, Real aspect, Real fov_degrees = 40);

// The bounds of what the renderer draws, planes excepted (they are unbounded).
AABB drawnBounds(const World& world);

struct RenderSettings {
    int width = 640, height = 480;
    int samples = 4;  // multisampling; lowered to what the context offers
    ClothColor cloth_color = ClothColor::Plain;
    ParticleColor particle_color = ParticleColor::Speed;
    bool legend = true;  // the colour bar, when a colour mode is in use
    // A view chosen by the caller (the studio's orbit camera) instead of the scene's
    // camera or the default view.
    std::optional<View> view;
    // The studio's display modes. Triangles (cloths, obstacles, the fluid surface) as
    // their edges rather than filled.
    bool wireframe = false;
    // Cloths as their vertices, the particles of the mass-spring model, rather than
    // their triangles.
    bool cloth_vertices = false;
    // A fluid surface the caller extracted (the studio, on demand), drawn in place of
    // the World's own (output { surface }) and, like it, in place of the particles.
    const surface::SurfaceMesh* surface = nullptr;
};

class Renderer {
  public:
    // Creates the off-screen context and compiles the shaders; throws GlUnavailableError.
    explicit Renderer(GlBackend backend = GlBackend::Auto);
    // Draws with the context current on the calling thread (the studio's QOpenGLWidget),
    // which must be current again at each call and when the renderer is destroyed.
    struct CurrentContext {};
    explicit Renderer(CurrentContext);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Draws the world's current state. Without a scene camera, the default view frames
    // the union of the bounds of every frame this renderer drew so far: it widens when
    // something leaves the picture and never narrows, so a video does not pump.
    Image render(const World& world, const RenderSettings& settings);
    // The same frame resolved into `framebuffer` of the current context (the studio's
    // widget framebuffer, settings.width x settings.height), with no read-back.
    void renderToFramebuffer(const World& world, const RenderSettings& settings,
                             unsigned framebuffer);
    // Loads every texture the scene names, so that a file libpng cannot read is an
    // InputError before a run writes anything (render() loads them too, lazily).
    void loadTextures(const SceneDesc& scene);
    const View& lastView() const;
    GlBackend backend() const;
    std::string rendererName() const;

  private:
    explicit Renderer(std::unique_ptr<GlContext> context);
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// PNG bytes of an image (libpng, 8-bit RGB, no metadata, so equal images give equal files).
std::vector<std::uint8_t> encodePng(const Image& image);

}  // namespace tomato::render
