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
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            case '\r': out += "\\r"; break;
            default: out += c;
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
const char* word(FluidSolverKind k) {
    switch (k) {
        case FluidSolverKind::SPH: return "sph";
        case FluidSolverKind::Clavet: return "clavet";
        case FluidSolverKind::DFSPH: return "dfsph";
        case FluidSolverKind::IISPH: return "iisph";
    }
    return "sph";
}

void writeCloth(std::ostringstream& o, const ClothDesc& c) {
    o << "  cloth " << quoteString(c.name) << " {\n";
    if (c.shape == ClothShape::Grid) {
        o << "    grid " << c.grid_nx << " " << c.grid_ny << " size " << num(c.size_x) << " "
          << num(c.size_y) << " center " << vec(c.center) << "\n";
    } else {
        o << "    mesh " << quoteString(c.mesh) << " scale " << num(c.scale) << " translate "
          << vec(c.translate) << "\n";
    }
    const auto& m = c.material;
    o << "    mass " << num(m.mass) << " stretch " << num(m.stretch) << " shear " << num(m.shear)
      << " bend " << num(m.bend) << "\n";
    o << "    damping " << cloth::toString(m.damping_model) << " " << num(m.damping) << "\n";
    o << "    air_friction " << num(m.air_friction) << " wind " << vec(m.wind) << "\n";
    if (c.pin_mode == PinMode::Indices && !c.pins.empty()) {
        o << "    pin";
        for (int p : c.pins) o << " " << p;
        o << "\n";
    } else {
        o << "    pin " << word(c.pin_mode) << "\n";
    }
    const auto& i = c.integrator;
    o << "    integrator " << cloth::toString(i.kind) << " dt " << num(i.dt) << " filter "
      << num(i.filter) << "\n";
    o << "    solver " << cloth::toString(i.solver) << " tol " << num(i.cg_tolerance)
      << " max_iter " << i.cg_max_iterations << "\n";
    o << "    on_instability " << cloth::toString(i.on_instability) << "\n";
    o << "  }\n";
}

void writeEmitter(std::ostringstream& o, const EmitterDesc& e) {
    switch (e.kind) {
        case EmitterKind::Block:
            o << "    block min " << vec(e.min) << " max " << vec(e.max) << " spacing "
              << num(e.spacing) << " velocity " << vec(e.velocity) << "\n";
            break;
        case EmitterKind::Sphere:
            o << "    sphere center " << vec(e.center) << " radius " << num(e.radius)
              << " spacing " << num(e.spacing) << " velocity " << vec(e.velocity) << "\n";
            break;
        case EmitterKind::Nozzle:
            o << "    nozzle at " << vec(e.center) << " direction " << vec(e.direction)
              << " radius " << num(e.radius) << " speed " << num(e.speed) << " from "
              << num(e.from) << " to " << num(e.to) << " spacing " << num(e.spacing) << "\n";
            break;
    }
}

void writeFluid(std::ostringstream& o, const FluidDesc& f) {
    o << "  fluid " << quoteString(f.name) << " {\n";
    // Fluid settings first: after a sphere or nozzle emitter, `radius` is the emitter's.
    o << "    solver " << word(f.solver) << " rest_density " << num(f.rest_density)
      << " stiffness " << num(f.stiffness) << " viscosity " << num(f.viscosity)
      << " surface_tension " << num(f.surface_tension) << "\n";
    o << "    radius " << num(f.radius) << " dt " << num(f.dt) << " cfl " << num(f.cfl)
      << " xsph " << num(f.xsph) << "\n";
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
    if (!b.height_map.empty()) o << "    height_map " << quoteString(b.height_map) << "\n";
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
    if (out.rib) o << " rib";
    if (out.surface) o << " surface";
    o << " resolution " << num(out.surface_resolution) << " visibility "
      << (out.visibility ? "on" : "off") << " }\n";
    o << "}\n";
    return o.str();
}

}  // namespace tomato
