// The fluid's parameters (thesis 9.1, 3.2.3.4): its solver and the solver's settings,
// and its emitters (blocks, spheres, nozzles).
#include "property_tables.h"

namespace tomato::studio {

bool locateEmitter(const SceneDesc& s, int flat, int& fluid, int& emitter) {
    if (flat < 0) return false;
    for (std::size_t f = 0; f < s.fluids.size(); ++f) {
        const int n = int(s.fluids[f].emitters.size());
        if (flat < n) {
            fluid = int(f);
            emitter = flat;
            return true;
        }
        flat -= n;
    }
    return false;
}

EmitterDesc& emitterAt(SceneDesc& s, int flat) {
    int f = 0, e = 0;
    locateEmitter(s, flat, f, e);
    return s.fluids[f].emitters[e];
}

std::vector<PropertySpec> fluidProperties() {
    using namespace spec;
    auto f = [](SceneDesc& s, int i) -> fluid::FluidSettings& { return s.fluids[i].settings; };
    std::vector<std::string> solvers;
    for (auto k : {fluid::SolverKind::SPH, fluid::SolverKind::Clavet, fluid::SolverKind::DFSPH})
        solvers.emplace_back(fluid::solverName(k));
    std::vector<PropertySpec> v;
    v.push_back(choice<fluid::SolverKind>(
        "solver", "solver", solvers,
        [=](SceneDesc& s, int i) -> fluid::SolverKind& { return f(s, i).solver; }));
    auto r = [&](const char* key, const char* label, Real fluid::FluidSettings::*member) {
        v.push_back(
            real(key, label, [=](SceneDesc& s, int i) -> Real& { return f(s, i).*member; }));
    };
    auto n = [&](const char* key, const char* label, int fluid::FluidSettings::*member) {
        v.push_back(
            integer(key, label, [=](SceneDesc& s, int i) -> int& { return f(s, i).*member; }));
    };
    using S = fluid::FluidSettings;
    r("rest_density", "rest density (kg/m3)", &S::rest_density);
    r("stiffness", "stiffness (m2/s2)", &S::stiffness);
    r("near_stiffness", "near stiffness (m2/s2)", &S::near_stiffness);
    r("viscosity", "viscosity (Pa s)", &S::viscosity);
    r("surface_tension", "surface tension (N/m)", &S::surface_tension);
    r("radius", "radius (m)", &S::radius);
    r("dt", "dt (s)", &S::dt);
    r("cfl", "cfl", &S::cfl);
    r("min_dt", "min dt (s)", &S::min_dt);
    r("xsph", "xsph", &S::xsph);
    r("wall_friction", "wall friction (1/s)", &S::wall_friction);
    r("density_tolerance", "density tolerance", &S::density_tolerance);
    r("divergence_tolerance", "divergence tolerance", &S::divergence_tolerance);
    r("max_density_tolerance", "max density tolerance", &S::max_density_tolerance);
    n("max_iterations", "max iterations", &S::max_iterations);
    n("reorder_interval", "reorder interval (steps)", &S::reorder_interval);
    return v;
}

std::vector<PropertySpec> emitterProperties() {
    using namespace spec;
    using fluid::EmitterKind;
    auto e = [](SceneDesc& s, int i) -> fluid::EmitterSettings& {
        return emitterAt(s, i).settings;
    };
    auto is = [](std::initializer_list<EmitterKind> kinds) {
        std::vector<EmitterKind> k(kinds);
        return [k](const SceneDesc& s, int i) {
            const EmitterKind kind = emitterAt(const_cast<SceneDesc&>(s), i).settings.kind;
            for (EmitterKind x : k)
                if (x == kind) return true;
            return false;
        };
    };
    std::vector<PropertySpec> v;
    std::vector<std::string> kinds;
    for (auto k : {EmitterKind::Block, EmitterKind::Sphere, EmitterKind::Nozzle})
        kinds.emplace_back(fluid::emitterName(k));
    PropertySpec kind = choice<EmitterKind>(
        "kind", "kind", kinds, [=](SceneDesc& s, int i) -> EmitterKind& { return e(s, i).kind; });
    // A new kind starts from a usable shape where its own fields are still unset, so
    // that the switch itself validates; the emitter's other values stay.
    // The fields the new kind does not have go back to their defaults, as a scene file
    // that names this kind reads (so saving and reading it gives the same scene).
    kind.set = [=](SceneDesc& s, int i, double x) {
        fluid::EmitterSettings& m = e(s, i);
        const fluid::EmitterSettings old = m, def;
        m.kind = static_cast<EmitterKind>(int(x));
        const Real a = 5 * m.spacing;
        if (m.kind != EmitterKind::Block) m.min = def.min, m.max = def.max;
        if (m.kind == EmitterKind::Block) m.center = def.center, m.radius = def.radius;
        if (m.kind != EmitterKind::Nozzle)
            m.direction = def.direction, m.speed = def.speed, m.from = def.from, m.to = def.to;
        if (m.kind == EmitterKind::Nozzle) m.velocity = def.velocity;
        // Where the emitter was: the old block's centre, or the old sphere's or nozzle's.
        const Vec3 c =
            old.kind == EmitterKind::Block ? Vec3(0.5 * (old.min + old.max)) : old.center;
        if (m.kind == EmitterKind::Block && !(m.min.array() < m.max.array()).all()) {
            m.min = c - Vec3::Constant(a);
            m.max = c + Vec3::Constant(a);
        }
        if (m.kind != EmitterKind::Block && !(m.radius > 0)) {
            m.center = c;
            m.radius = a;
        }
        if (m.kind == EmitterKind::Nozzle) {
            if (!(m.speed > 0)) m.speed = 1;
            if (!(m.to > m.from)) m.to = m.from + 1;
            if (!(m.direction.norm() > 0)) m.direction = Vec3(0, -1, 0);
        }
    };
    v.push_back(kind);
    v.push_back(
        when(vector("min", "min (m)", [=](SceneDesc& s, int i) -> Vec3& { return e(s, i).min; }),
             is({EmitterKind::Block})));
    v.push_back(
        when(vector("max", "max (m)", [=](SceneDesc& s, int i) -> Vec3& { return e(s, i).max; }),
             is({EmitterKind::Block})));
    v.push_back(when(vector("center", "center (m)",
                            [=](SceneDesc& s, int i) -> Vec3& { return e(s, i).center; }),
                     is({EmitterKind::Sphere})));
    v.push_back(when(
        vector("at", "outlet (m)", [=](SceneDesc& s, int i) -> Vec3& { return e(s, i).center; }),
        is({EmitterKind::Nozzle})));
    v.push_back(when(vector("direction", "direction",
                            [=](SceneDesc& s, int i) -> Vec3& { return e(s, i).direction; }),
                     is({EmitterKind::Nozzle})));
    v.push_back(when(
        real("radius", "radius (m)", [=](SceneDesc& s, int i) -> Real& { return e(s, i).radius; }),
        is({EmitterKind::Sphere, EmitterKind::Nozzle})));
    v.push_back(when(
        real("speed", "speed (m/s)", [=](SceneDesc& s, int i) -> Real& { return e(s, i).speed; }),
        is({EmitterKind::Nozzle})));
    v.push_back(
        when(real("from", "from (s)", [=](SceneDesc& s, int i) -> Real& { return e(s, i).from; }),
             is({EmitterKind::Nozzle})));
    v.push_back(when(real("to", "to (s)", [=](SceneDesc& s, int i) -> Real& { return e(s, i).to; }),
                     is({EmitterKind::Nozzle})));
    v.push_back(when(vector("velocity", "velocity (m/s)",
                            [=](SceneDesc& s, int i) -> Vec3& { return e(s, i).velocity; }),
                     is({EmitterKind::Block, EmitterKind::Sphere})));
    v.push_back(real("spacing", "spacing (m)",
                     [=](SceneDesc& s, int i) -> Real& { return e(s, i).spacing; }));
    return v;
}

}  // namespace tomato::studio
