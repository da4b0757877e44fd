#pragma once
// SceneDesc: what the user asks for, as plain serialisable values in SI units — the
// output of the scene-language parser (grammar/) and the input of the World builder
// (scene/world.h). Kept apart from run-time state, as Jolt keeps creation settings
// apart from motion properties. parse(write(s)) == s holds for every SceneDesc the
// parser accepts (scene/scene_writer.h); source locations are provenance, not content,
// and never take part in that comparison.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cloth/cloth_settings.h"
#include "core/error.h"
#include "core/types.h"
#include "fluid/fluid_settings.h"

namespace tomato {

// Where an object and each of its keywords were written; used by validation to point
// at the offending value. Compares equal to any other Provenance.
struct Provenance {
    SourceLocation loc;                          // the object's name (or keyword)
    std::map<std::string, SourceLocation> keys;  // keyword -> its location
    const SourceLocation& at(const std::string& key) const {
        auto it = keys.find(key);
        return it == keys.end() ? loc : it->second;
    }
    bool operator==(const Provenance&) const { return true; }
};

// ---- surface maps --------------------------------------------------------------------

// `maps "file.png" [height H]` on a cloth or a mesh obstacle: one composite PNG (thesis
// sec. 6.4, fig. 6.7; contact/surface_map.h): red the height, H metres at red 255 (0, the
// default: no thickening), green the normal coefficient (0: a hole), blue the tangential
// coefficient. Empty file: no map.
struct MapDesc {
    std::string file;
    Real height = 0;
    bool empty() const { return file.empty(); }
    bool operator==(const MapDesc&) const = default;
};

// ---- cloth ---------------------------------------------------------------------------

enum class ClothShape { Grid, Mesh };
enum class PinMode { None, Corners, Indices };

struct ClothDesc {
    std::string name;
    ClothShape shape = ClothShape::Grid;
    // grid: nx × ny vertices, size_x × size_y metres, horizontal (XZ plane) about center
    int grid_nx = 32, grid_ny = 32;
    Real size_x = 1.0, size_y = 1.0;
    Vec3 center = Vec3::Zero();
    // mesh: a triangle mesh file (OBJ, PLY, STL, ...), path as written in the scene and
    // resolved against the scene file's folder; scaled then translated.
    std::string mesh;
    Real scale = 1.0;
    Vec3 translate = Vec3::Zero();

    cloth::Material material;
    PinMode pin_mode = PinMode::None;
    std::vector<int> pins;  // vertex indices when pin_mode == Indices
    cloth::IntegratorSettings integrator;
    // A PNG drawn on the cloth in PNG frames (grid UVs: the whole image over the grid),
    // resolved like `mesh`; empty: the plain colour.
    std::string texture;
    // Coulomb friction of particles sliding on the cloth (contact response, eq. 6.13).
    Real static_friction = 0, dynamic_friction = 0;
    MapDesc maps;  // its surface map: a grid's own coordinates, or the mesh file's UVs
    // Contact thickness, m (> 0): cloth contacts keep the surfaces this far apart
    // (docs/contact.md "Self-contact").
    Real thickness = 0.001;
    // Whether the cloth collides with itself (vertex–triangle and edge–edge CCD, rigid
    // impact zones). Contact between two cloths is always on.
    bool self_contact = false;
    // Boundary samples on the cloth in every fluid's density and pressure (docs/fluid.md
    // "Moving samples"); false leaves the liquid to feel it through the contacts alone
    // (tests and benchmarks compare the two; the scene language has no keyword for it).
    bool fluid_samples = true;

    Provenance where;
    bool operator==(const ClothDesc&) const = default;
};

// ---- fluid (semantics: SPH issue) ----------------------------------------------------

// The language's emitter kinds are the fluid module's (no mirrored enum to keep in step).
using fluid::EmitterKind;

// One emitter: the fluid module's settings as they are, plus where they were written.
struct EmitterDesc {
    fluid::EmitterSettings settings;
    Provenance where;
    bool operator==(const EmitterDesc&) const = default;
};

struct FluidDesc {
    std::string name;
    std::vector<EmitterDesc> emitters;
    // The solver and its parameters, defaults included, as the fluid module takes them.
    // settings.name is derived: the builder (fluidSettings) sets it from `name`, and
    // comparisons ignore it, so a desc built by hand need not keep the two in step.
    fluid::FluidSettings settings;
    Provenance where;
    bool operator==(const FluidDesc& o) const {
        fluid::FluidSettings a = settings, b = o.settings;
        a.name = b.name = name;
        return name == o.name && emitters == o.emitters && a == b;
    }
};

// ---- obstacles -----------------------------------------------------------------------

enum class ObstacleShape { Mesh, Box, Plane, Sphere };

struct ObstacleDesc {
    std::string name;
    ObstacleShape shape = ObstacleShape::Plane;
    std::string mesh;  // Mesh
    Real scale = 1.0;
    Vec3 translate = Vec3::Zero();
    Vec3 min = Vec3::Zero(), max = Vec3::Zero();        // Box
    bool inside = false;                                // Box: keep things inside it
    Vec3 point = Vec3::Zero(), normal = Vec3(0, 1, 0);  // Plane
    Vec3 center = Vec3::Zero();                         // Sphere
    Real radius = 0;
    MapDesc maps;  // a mesh obstacle's surface map (needs the mesh's UVs)
    Real static_friction = 0, dynamic_friction = 0;
    std::string texture;  // PNG drawn in PNG frames, one image per metre (planar mapping)
    Provenance where;
    bool operator==(const ObstacleDesc&) const = default;
};

// ---- view and outputs ----------------------------------------------------------------

struct CameraDesc {
    Vec3 eye = Vec3(0, 1.5, 2.5);
    Vec3 target = Vec3(0, 0.8, 0);
    Vec3 up = Vec3(0, 1, 0);
    Real fov = 45;  // vertical, degrees
    Provenance where;
    bool operator==(const CameraDesc&) const = default;
};

struct LightDesc {
    Vec3 position = Vec3(2, 4, 2);
    Real intensity = 1;
    Vec3 color = Vec3(1, 1, 1);
    Provenance where;
    bool operator==(const LightDesc&) const = default;
};

// How PNG frames colour cloths: their material colour, or each vertex's speed (the
// thesis shows a cloth's velocities as colours, fig. 4.4 and 4.5).
enum class ClothColor { Plain, Velocity };
// The scalar field of the fluid surface (docs/surface.md): Zhu & Bridson 2005 (flat
// where the liquid is flat) or the thesis' eq. 7.1.
enum class SurfaceField { ZhuBridson, Thesis };
// How PNG frames colour fluid particles.
enum class ParticleColor { Speed, Density, Pressure };

struct OutputDesc {
    bool obj = true;   // cloth_<name>_<frame>.obj
    bool ply = false;  // fluid_<name>_<frame>.ply
    bool png = false;  // frame_<frame>.png
    int png_width = 640, png_height = 480;
    ClothColor cloth_color = ClothColor::Plain;           // `color plain|velocity`
    ParticleColor particle_color = ParticleColor::Speed;  // `particles speed|density|pressure`
    bool rib = false;                                     // frame_<frame>.rib
    bool surface = false;                                 // surface_<frame>.obj (marching cubes)
    Real surface_resolution = 0.005;                      // voxel size, m
    bool visibility = true;  // visibility correction against membranes (ch. 7)
    SurfaceField surface_field = SurfaceField::ZhuBridson;  // `field zhu_bridson|thesis`
    Provenance where;
    bool operator==(const OutputDesc&) const = default;
};

// ---- the scene -----------------------------------------------------------------------

struct SceneDesc {
    std::string name;
    Real duration = 1.0;  // s
    Real fps = 30;
    Vec3 gravity = Vec3(0, -9.81, 0);
    std::vector<ClothDesc> cloths;
    std::vector<FluidDesc> fluids;
    std::vector<ObstacleDesc> obstacles;
    std::optional<CameraDesc> camera;
    std::vector<LightDesc> lights;
    OutputDesc output;

    // Not content: the file it came from, used to resolve relative mesh/map paths.
    std::string source_file;
    Provenance where;

    int frameCount() const;  // ceil(duration * fps), at least 1
    bool operator==(const SceneDesc& o) const {
        return name == o.name && duration == o.duration && fps == o.fps && gravity == o.gravity &&
               cloths == o.cloths && fluids == o.fluids && obstacles == o.obstacles &&
               camera == o.camera && lights == o.lights && output == o.output;
    }
};

// Resolves a path written in a scene against the folder of the scene file.
std::string resolveScenePath(const SceneDesc& scene, const std::string& path);

}  // namespace tomato
