#pragma once
// RenderMan RIB export (frame_<frame>.rib): one self-contained file per frame that a
// RenderMan-compatible renderer (Pixie, Aqsis, 3Delight, RenderMan) turns into an image,
// as the thesis rendered its figures with Pixie (fig. 9.6, 9.7). Each file holds the
// Display, Format and perspective Projection, the camera transform, the scene's lights
// (or one key light when it has none) plus an ambient light, and one attribute block per object
// with its own plastic material: cloths and bounded obstacles as PointsPolygons with per-vertex
// "P", "N" and "st" (an imported mesh with UVs: "facevarying" st, one pair per triangle corner,
// t = 1 - v), planes as a large finite quad, fluids as Points with a "constantwidth" of one
// particle spacing. Nothing here touches OpenGL; docs/rendering.md "RIB" says how to
// render the files.
#include <array>
#include <ostream>
#include <string>

#include "core/aabb.h"
#include "core/types.h"
#include "scene/scene_desc.h"
#include "scene/world.h"

namespace tomato::io {

struct RibSettings {
    std::string image = "frame.png";  // what Display names; Pixie writes a PNG for ".png"
    int width = 640, height = 480;    // Format, pixels
    CameraDesc camera;                // the view (the scene's camera, or ribCamera())
    int pixel_samples = 4;            // PixelSamples N N: antialiasing
    std::string title;                // a comment line at the top (scene, frame, time)
    // The thesis' two-pass caustics: a photon pass (Pixie's "photon" hider, the particles
    // as water spheres) writes `caustic_map`, then the beauty pass adds the light the
    // shader causticlightShader() reads from it. The shader must be compiled where the
    // renderer finds it (Pixie: sdrc causticlight.sl).
    bool caustics = false;
    int photons = 300000;
    std::string caustic_map = "frame.cpm";
};

// The RenderMan Shading Language source of the "causticlight" light shader that a RIB
// written with caustics on names (causticlight.sl).
const char* causticlightShader();

// Where the scene is: cloths (with room below each one to hang or sag by its own
// largest extent, down to the lowest bounded obstacle), fluid particles and bounded
// obstacles; planes are unbounded and left out. Empty when the scene has none.
AABB sceneBounds(const World& world);

// The scene's camera when it has a camera block; otherwise a view of the centre of
// `bounds` from the front (+z), 20 degrees to the right and 25 up, with the default
// field of view, far enough that the bounds' enclosing sphere fits at this aspect ratio.
CameraDesc ribCamera(const SceneDesc& scene, const AABB& bounds, int width, int height);

// The world-to-camera matrix the RIB sets (RenderMan's left-handed camera space: x right,
// y up, z into the screen), column-vector convention: p_camera = M * (p, 1).
Eigen::Matrix<Real, 4, 4> ribWorldToCamera(const CameraDesc& camera);

// The pixel (x right from the left edge, y down from the top edge, in pixels) where the
// RIB's projection puts `p`; z is the depth along the view (negative behind the camera).
Vec3 ribProject(const CameraDesc& camera, int width, int height, const Vec3& p);

// Writes the current state of `world` as one RIB frame numbered `frame`. Throws
// std::runtime_error when any position is not finite: a NaN never reaches a file.
void writeRib(std::ostream& out, const World& world, int frame, const RibSettings& settings);

// writeRib into `path`, atomically (io/atomic_file.h): nothing is left on failure.
void writeRibFile(const std::string& path, const World& world, int frame,
                  const RibSettings& settings);

}  // namespace tomato::io
