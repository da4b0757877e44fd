#include "scene/scene_writer.h"

#include <charconv>
#include <sstream>

namespace tomato {

std::string formatReal(double v) {
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    (void)ec;  // 64 bytes hold any double's shortest form
    return std::string(buf, end);
}

std::string quoteString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\r':
                out += "\\r";
                break;
            default:
                out += c;
        }
    }
    return out + "\"";
}

namespace {

std::string vec(const Vec3& v) {
    return formatReal(v.x()) + " " + formatReal(v.y()) + " " + formatReal(v.z());
}
std::string num(double v) { return formatReal(v); }

const char* word(PinMode m) { return m == PinMode::Corners ? "corners" : "none"; }

void writeCloth(std::ostringstream& o, const ClothDesc& c) {
    o << "  cloth " << quoteString(c.name) << " {\n";
    if (c.shape == ClothShape::Grid) {
        o << "    grid " << c.grid_nx << " " << c.grid_ny << " size " << num(c.size_x) << " "
          << num(c.size_y) << " center " << vec(c.center) << "\n";
    } else {
        o << "    mesh " << quoteString(c.mesh) << " scale " << num(c.scale) << " translate "
          << vec(c.translate) << "\n";
    }
    if (!c.texture.empty()) o << "    texture " << quoteString(c.texture) << "\n";
    const auto& m = c.material;
    o << "    mass " << num(m.mass) << " stretch " << num(m.stretch) << " shear " << num(m.shear)
      << " bend " << num(m.bend) << "\n";
    o << "    damping " << cloth::toString(m.damping_model) << " " << num(m.damping) << "\n";
    o << "    air_friction " << num(m.air_friction) << " wind " << vec(m.wind) << "\n";
    if (c.static_friction != 0 || c.dynamic_friction != 0)
        o << "    friction " << num(c.static_friction) << " " << num(c.dynamic_friction) << "\n";
    if (c.thickness != ClothDesc{}.thickness) o << "    thickness " << num(c.thickness) << "\n";
    if (c.pin_mode == PinMode::Indices && !c.pins.empty()) {
        o << "    pin";
        for (int p : c.pins) o << " " << p;
        o << "\n";
    } else {
        o << "    pin " << word(c.pin_mode) << "\n";
    }
    const auto& i = c.integrator;
    o << "    integrator " << cloth::toString(i.kind) << " dt " << num(i.dt) << " filter "
      << num(i.filter) << " " << cloth::toString(i.filter_form) << "\n";
    o << "    solver " << cloth::toString(i.solver) << " tol " << num(i.cg_tolerance)
      << " max_iter " << i.cg_max_iterations << "\n";
    o << "    on_instability " << cloth::toString(i.on_instability) << "\n";
    o << "  }\n";
}

void writeEmitter(std::ostringstream& o, const EmitterDesc& d) {
    const fluid::EmitterSettings& e = d.settings;
    switch (e.kind) {
        case EmitterKind::Block:
            o << "    block min " << vec(e.min) << " max " << vec(e.max) << " spacing "
              << num(e.spacing) << " velocity " << vec(e.velocity) << "\n";
            break;
        case EmitterKind::Sphere:
            o << "    sphere center " << vec(e.center) << " radius " << num(e.radius) << " spacing "
              << num(e.spacing) << " velocity " << vec(e.velocity) << "\n";
            break;
        case EmitterKind::Nozzle:
            o << "    nozzle at " << vec(e.center) << " direction " << vec(e.direction)
              << " radius " << num(e.radius) << " speed " << num(e.speed) << " from " << num(e.from)
              << " to " << num(e.to) << " spacing " << num(e.spacing) << "\n";
            break;
    }
}

void writeFluid(std::ostringstream& o, const FluidDesc& f) {
    o << "  fluid " << quoteString(f.name) << " {\n";
    // Fluid settings first: after a sphere or nozzle emitter, `radius` is the emitter's.
    // Every setting the language has is written; pair_loops is not in the language
    // (fluid_settings.h) and is not written.
    const fluid::FluidSettings& s = f.settings;
    o << "    solver " << fluid::solverName(s.solver) << " rest_density " << num(s.rest_density)
      << " stiffness " << num(s.stiffness) << " near_stiffness " << num(s.near_stiffness)
      << " viscosity " << num(s.viscosity) << " surface_tension " << num(s.surface_tension) << "\n";
    o << "    radius " << num(s.radius) << " dt " << num(s.dt) << " cfl " << num(s.cfl)
      << " min_dt " << num(s.min_dt) << " xsph " << num(s.xsph) << " wall_friction "
      << num(s.wall_friction) << "\n";
    o << "    density_tolerance " << num(s.density_tolerance) << " divergence_tolerance "
      << num(s.divergence_tolerance) << " max_density_tolerance " << num(s.max_density_tolerance)
      << " max_iterations " << s.max_iterations << " reorder_interval " << s.reorder_interval
      << "\n";
    for (const auto& e : f.emitters) writeEmitter(o, e);
    o << "  }\n";
}

void writeObstacle(std::ostringstream& o, const ObstacleDesc& b) {
    o << "  obstacle " << quoteString(b.name) << " {\n    ";
    switch (b.shape) {
        case ObstacleShape::Mesh:
            o << "mesh " << quoteString(b.mesh) << " scale " << num(b.scale) << " translate "
              << vec(b.translate);
            break;
        case ObstacleShape::Box:
            o << "box min " << vec(b.min) << " max " << vec(b.max) << (b.inside ? " inside" : "");
            break;
        case ObstacleShape::Plane:
            o << "plane point " << vec(b.point) << " normal " << vec(b.normal);
            break;
        case ObstacleShape::Sphere:
            o << "sphere center " << vec(b.center) << " radius " << num(b.radius);
            break;
    }
    o << "\n";
    if (!b.friction_map.empty()) o << "    maps " << quoteString(b.friction_map) << "\n";
    if (!b.texture.empty()) o << "    texture " << quoteString(b.texture) << "\n";
    if (!b.height_map.empty()) o << "    height_map " << quoteString(b.height_map) << "\n";
    // Maps and height maps are not honoured by this build (scene_validation.h): written
    // only when set, so a scene without them stays valid once written; friction too.
    if (b.static_friction != 0 || b.dynamic_friction != 0)
        o << "    friction " << num(b.static_friction) << " " << num(b.dynamic_friction) << "\n";
    o << "  }\n";
}

}  // namespace

std::string writeScene(const SceneDesc& s) {
    std::ostringstream o;
    o << "# Written by tomato (scene/scene_writer.cpp); units SI.\n";
    o << "scene " << quoteString(s.name) << " {\n";
    o << "  duration " << num(s.duration) << "  fps " << num(s.fps) << "  gravity "
      << vec(s.gravity) << "\n";
    for (const auto& c : s.cloths) writeCloth(o, c);
    for (const auto& f : s.fluids) writeFluid(o, f);
    for (const auto& b : s.obstacles) writeObstacle(o, b);
    if (s.camera) {
        const auto& c = *s.camera;
        o << "  camera { eye " << vec(c.eye) << " target " << vec(c.target) << " up " << vec(c.up)
          << " fov " << num(c.fov) << " }\n";
    }
    for (const auto& l : s.lights) {
        o << "  light { position " << vec(l.position) << " intensity " << num(l.intensity)
          << " color " << vec(l.color) << " }\n";
    }
    const auto& out = s.output;
    o << "  output {";
    if (out.obj) o << " obj";
    if (out.ply) o << " ply";
    if (out.png) o << " png " << out.png_width << " " << out.png_height;
    // The colour modes only when they differ from the defaults, so scenes without PNG
    // frames read as before.
    if (out.cloth_color != OutputDesc{}.cloth_color)
        o << " color " << (out.cloth_color == ClothColor::Velocity ? "velocity" : "plain");
    if (out.particle_color != OutputDesc{}.particle_color)
        o << " particles "
          << (out.particle_color == ParticleColor::Density    ? "density"
              : out.particle_color == ParticleColor::Pressure ? "pressure"
                                                              : "speed");
    if (out.rib) o << " rib";
    if (out.surface) o << " surface";
    // The surface's settings only when they are in use or differ from the defaults.
    const OutputDesc defaults;
    if (out.surface || !(out.surface_resolution == defaults.surface_resolution) ||
        out.visibility != defaults.visibility || out.surface_field != defaults.surface_field)
        o << " resolution " << num(out.surface_resolution) << " visibility "
          << (out.visibility ? "on" : "off") << " field "
          << (out.surface_field == SurfaceField::Thesis ? "thesis" : "zhu_bridson");
    o << " }\n";
    o << "}\n";
    return o.str();
}

}  // namespace tomato
