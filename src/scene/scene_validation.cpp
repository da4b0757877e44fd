#include "scene/scene_validation.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "scene/scene_writer.h"

namespace tomato {

namespace {

// Collects findings about one object; `where` gives the keyword locations.
class Findings {
  public:
    Findings(std::vector<Diagnostic>& out, const Provenance& where) : out_(out), where_(where) {}

    void error(const std::string& key, std::string message) {
        out_.push_back(Diagnostic{where_.at(key), std::move(message)});
    }
    // "<label> must be > 0, got -1"
    void positive(const std::string& key, const std::string& label, double v) {
        if (!(v > 0)) error(key, label + " must be > 0, got " + formatReal(v));
    }
    void nonNegative(const std::string& key, const std::string& label, double v) {
        if (!(v >= 0)) error(key, label + " must be >= 0, got " + formatReal(v));
    }
    void finite(const std::string& key, const std::string& label, const Vec3& v) {
        if (!v.allFinite()) error(key, label + " must be finite");
    }
    void nonZero(const std::string& key, const std::string& label, const Vec3& v) {
        if (!(v.norm() > 0) || !v.allFinite())
            error(key, label + " must be a non-zero vector, got 0 0 0");
    }
    void boxOrder(const std::string& key, const std::string& label, const Vec3& lo,
                  const Vec3& hi) {
        if (!(lo.array() < hi.array()).all())
            error(key, label + " min must be < max on every axis, got min " + formatReal(lo.x()) +
                           " " + formatReal(lo.y()) + " " + formatReal(lo.z()) + " max " +
                           formatReal(hi.x()) + " " + formatReal(hi.y()) + " " +
                           formatReal(hi.z()));
    }
    // `object` names who needs the file ("cloth \"hanky\""), so the message stands alone.
    void fileExists(const SceneDesc& scene, const std::string& object, const std::string& key,
                    const std::string& what, const std::string& path) {
        const std::string resolved = resolveScenePath(scene, path);
        std::error_code ec;
        if (path.empty() || !std::filesystem::is_regular_file(resolved, ec))
            error(key, object + ": " + what + " file '" + path + "' not found (looked for " +
                           resolved +
                           "); paths are relative to the scene file's folder: fix the path or add "
                           "the file");
    }

  private:
    std::vector<Diagnostic>& out_;
    const Provenance& where_;
};

void validateCloth(const SceneDesc& scene, const ClothDesc& c, std::vector<Diagnostic>& out) {
    Findings f(out, c.where);
    if (c.shape == ClothShape::Grid) {
        if (c.grid_nx < 2 || c.grid_ny < 2)
            f.error("grid", "grid must be at least 2 x 2 vertices, got " +
                                std::to_string(c.grid_nx) + " x " + std::to_string(c.grid_ny));
        else if (static_cast<long long>(c.grid_nx) * c.grid_ny > 100'000'000LL)
            f.error("grid", "grid has more than 1e8 vertices (" + std::to_string(c.grid_nx) +
                                " x " + std::to_string(c.grid_ny) + ")");
        f.positive("size", "size x", c.size_x);
        f.positive("size", "size y", c.size_y);
        f.finite("center", "center", c.center);
    } else {
        f.fileExists(scene, "cloth \"" + c.name + "\"", "mesh", "mesh", c.mesh);
        f.positive("scale", "scale", c.scale);
        f.finite("translate", "translate", c.translate);
    }
    if (!c.texture.empty())
        f.fileExists(scene, "cloth \"" + c.name + "\"", "texture", "texture", c.texture);
    const auto& m = c.material;
    f.positive("mass", "mass", m.mass);
    f.positive("stretch", "stretch", m.stretch);
    f.nonNegative("shear", "shear", m.shear);
    f.nonNegative("bend", "bend", m.bend);
    f.nonNegative("damping", "damping", m.damping);
    f.nonNegative("air_friction", "air_friction", m.air_friction);
    f.nonNegative("friction", "static friction", c.static_friction);
    f.nonNegative("friction", "dynamic friction", c.dynamic_friction);
    f.positive("thickness", "thickness", c.thickness);
    f.finite("wind", "wind", m.wind);

    if (c.pin_mode == PinMode::Corners && c.shape == ClothShape::Mesh)
        f.error("pin", "pin corners needs a grid cloth; pin a mesh by vertex indices");
    if (c.pin_mode == PinMode::Indices) {
        if (c.pins.empty()) f.error("pin", "pin needs corners, none or at least one vertex index");
        const long long n = c.shape == ClothShape::Grid
                                ? static_cast<long long>(c.grid_nx) * c.grid_ny
                                : -1;  // a mesh's vertex count is known once it is loaded
        std::set<int> seen;
        for (int p : c.pins) {
            if (p < 0) {
                f.error("pin", "pin index must be >= 0, got " + std::to_string(p));
            } else if (n >= 0 && p >= n) {
                f.error("pin", "pin index " + std::to_string(p) + " out of range: the grid has " +
                                   std::to_string(n) + " vertices (0 to " + std::to_string(n - 1) +
                                   ")");
            } else if (!seen.insert(p).second) {
                f.error("pin", "pin index " + std::to_string(p) + " listed twice");
            }
        }
    }
    const auto& i = c.integrator;
    f.positive("dt", "dt", i.dt);
    f.nonNegative("filter", "filter", i.filter);
    f.positive("tol", "tol", i.cg_tolerance);
    if (i.cg_max_iterations < 1)
        f.error("max_iter", "max_iter must be >= 1, got " + std::to_string(i.cg_max_iterations));
}

void validateEmitter(const EmitterDesc& d, std::vector<Diagnostic>& out) {
    Findings f(out, d.where);
    const fluid::EmitterSettings& e = d.settings;
    f.positive("spacing", "spacing", e.spacing);
    switch (e.kind) {
        case EmitterKind::Block:
            f.boxOrder("max", "block", e.min, e.max);
            f.finite("velocity", "velocity", e.velocity);
            if (e.spacing > 0 && (e.min.array() < e.max.array()).all()) {
                const Vec3 n = (e.max - e.min) / e.spacing;
                if (n.prod() > 1e8) f.error("spacing", "block would hold more than 1e8 particles");
            }
            break;
        case EmitterKind::Sphere:
            f.finite("center", "center", e.center);
            f.positive("radius", "radius", e.radius);
            f.finite("velocity", "velocity", e.velocity);
            if (e.spacing > 0 && e.radius > 0 && std::pow(2 * e.radius / e.spacing, 3) > 1e8)
                f.error("spacing", "sphere would hold more than 1e8 particles");
            break;
        case EmitterKind::Nozzle:
            f.finite("at", "at", e.center);
            f.nonZero("direction", "direction", e.direction);
            f.positive("radius", "radius", e.radius);
            f.positive("speed", "speed", e.speed);
            f.nonNegative("from", "from", e.from);
            if (!(e.to > e.from))
                f.error("to", "to must be > from, got from " + formatReal(e.from) + " to " +
                                  formatReal(e.to));
            break;
    }
}

void validateFluid(const FluidDesc& fl, std::vector<Diagnostic>& out) {
    Findings f(out, fl.where);
    std::vector<fluid::EmitterSettings> emitters;
    for (const auto& e : fl.emitters) {
        validateEmitter(e, out);
        emitters.push_back(e.settings);
    }
    // The fluid module's own checks (the ones Fluid's constructor makes), each put at
    // the keyword of the setting it concerns.
    for (const fluid::SettingIssue& i : fluid::validateFluid(fl.settings, emitters)) {
        if (i.emitter >= 0 && i.emitter < int(fl.emitters.size()))
            Findings(out, fl.emitters[i.emitter].where).error(i.key, i.message);
        else if (i.key.empty())  // the fluid as a whole: name it
            f.error(i.key, "fluid " + quoteString(fl.name) + " " + i.message);
        else
            f.error(i.key, i.message);
    }
}

void validateObstacle(const SceneDesc& scene, const ObstacleDesc& o, std::vector<Diagnostic>& out) {
    Findings f(out, o.where);
    switch (o.shape) {
        case ObstacleShape::Mesh:
            f.fileExists(scene, "obstacle \"" + o.name + "\"", "mesh", "mesh", o.mesh);
            f.positive("scale", "scale", o.scale);
            f.finite("translate", "translate", o.translate);
            break;
        case ObstacleShape::Box:
            f.boxOrder("max", "box", o.min, o.max);
            break;
        case ObstacleShape::Plane:
            f.finite("point", "point", o.point);
            f.nonZero("normal", "normal", o.normal);
            break;
        case ObstacleShape::Sphere:
            f.finite("center", "center", o.center);
            f.positive("radius", "radius", o.radius);
            break;
    }
    if (!o.friction_map.empty())
        f.fileExists(scene, "obstacle \"" + o.name + "\"", "maps", "friction map", o.friction_map);
    if (!o.texture.empty())
        f.fileExists(scene, "obstacle \"" + o.name + "\"", "texture", "texture", o.texture);
    if (!o.height_map.empty())
        f.fileExists(scene, "obstacle \"" + o.name + "\"", "height_map", "height map",
                     o.height_map);
    f.nonNegative("friction", "static friction", o.static_friction);
    f.nonNegative("friction", "dynamic friction", o.dynamic_friction);
}

void validateView(const SceneDesc& s, std::vector<Diagnostic>& out) {
    if (s.camera) {
        const auto& c = *s.camera;
        Findings f(out, c.where);
        if (!(c.fov > 0 && c.fov < 180))
            f.error("fov", "fov must be in (0, 180) degrees, got " + formatReal(c.fov));
        const Vec3 view = c.target - c.eye;
        if (!(view.norm() > 0)) f.error("target", "camera target must differ from eye");
        f.nonZero("up", "up", c.up);
        if (view.norm() > 0 && c.up.norm() > 0 &&
            view.normalized().cross(c.up.normalized()).norm() < 1e-9)
            f.error("up", "camera up must not be parallel to the view direction");
    }
    for (const auto& l : s.lights) {
        Findings f(out, l.where);
        f.nonNegative("intensity", "intensity", l.intensity);
        if (!(l.color.array() >= 0).all() || !l.color.allFinite())
            f.error("color", "color components must be >= 0");
        f.finite("position", "position", l.position);
    }
    const auto& o = s.output;
    Findings f(out, o.where);
    if (o.png &&
        (o.png_width < 1 || o.png_height < 1 || o.png_width > 16384 || o.png_height > 16384))
        f.error("png", "png size must be 1 to 16384 pixels each way, got " +
                           std::to_string(o.png_width) + " x " + std::to_string(o.png_height));
    f.positive("resolution", "resolution", o.surface_resolution);
}

// Statements the language has but this build cannot honour yet: parsed (and written)
// so that scenes using them keep them, rejected here so that a run never silently
// drops what the user asked for. A statement counts when its keyword was written or
// its value differs from the default (a desc built in code has no provenance).
void validateAvailable(const SceneDesc& s, std::vector<Diagnostic>& out) {
    const std::string not_yet = " not available in this build yet";
    for (const auto& o : s.obstacles) {
        Findings f(out, o.where);
        const auto given = [&](const char* key, bool set) {
            return set || o.where.keys.count(key) > 0;
        };
        if (given("maps", !o.friction_map.empty()))
            f.error("maps",
                    "friction maps ('maps') are" + not_yet + ": nothing reads them; remove 'maps'");
        if (given("height_map", !o.height_map.empty()))
            f.error("height_map",
                    "height maps are" + not_yet + ": nothing reads them; remove 'height_map'");
    }
}

}  // namespace

std::vector<Diagnostic> validateScene(const SceneDesc& s, Unavailable unavailable) {
    std::vector<Diagnostic> out;
    {
        Findings f(out, s.where);
        if (s.name.empty()) f.error("", "scene name must not be empty");
        f.positive("duration", "duration", s.duration);
        f.positive("fps", "fps", s.fps);
        if (s.duration > 0 && s.fps > 0 && s.duration * s.fps > 1e7)
            f.error("duration", "duration * fps is more than 1e7 frames");
        f.finite("gravity", "gravity", s.gravity);
    }
    // Output files are named by object (cloth_<name>_0001.obj): names must be unique
    // across kinds and usable in a file name.
    std::map<std::string, std::pair<std::string, SourceLocation>> names;
    const auto name = [&](const std::string& kind, const std::string& n, const Provenance& where) {
        Findings f(out, where);
        if (n.empty()) {
            f.error("", kind + " name must not be empty");
            return;
        }
        if (n.find_first_of(std::string("/\\\0", 3)) != std::string::npos)
            f.error("", kind + " name " + quoteString(n) + " must not contain '/', '\\' or NUL");
        auto [it, inserted] = names.emplace(n, std::make_pair(kind, where.loc));
        if (!inserted) {
            const auto& [first_kind, first_at] = it->second;
            f.error("", "duplicate object name " + quoteString(n) + " (first used by " +
                            first_kind +
                            (first_at.line > 0 ? " at " + first_at.str() : std::string()) + ")");
        }
    };
    for (const auto& c : s.cloths) {
        name("cloth", c.name, c.where);
        validateCloth(s, c, out);
    }
    for (const auto& fl : s.fluids) {
        name("fluid", fl.name, fl.where);
        validateFluid(fl, out);
    }
    for (const auto& o : s.obstacles) {
        name("obstacle", o.name, o.where);
        validateObstacle(s, o, out);
    }
    validateView(s, out);
    if (unavailable == Unavailable::Reject) validateAvailable(s, out);
    return out;
}

}  // namespace tomato
