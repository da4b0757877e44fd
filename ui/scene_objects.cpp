#include "scene_objects.h"

#include <set>

#include "property_tables.h"

namespace tomato::studio {

namespace {

// "cloth", then "cloth2", "cloth3": the first name no object of the scene has.
std::string freeName(const SceneDesc& s, const std::string& base) {
    std::set<std::string> used;
    for (const auto& c : s.cloths) used.insert(c.name);
    for (const auto& f : s.fluids) used.insert(f.name);
    for (const auto& o : s.obstacles) used.insert(o.name);
    if (!used.count(base)) return base;
    for (int k = 2;; ++k)
        if (!used.count(base + std::to_string(k))) return base + std::to_string(k);
}

ClothDesc newCloth(const SceneDesc& s) {
    ClothDesc c;
    c.name = freeName(s, "cloth");
    c.grid_nx = c.grid_ny = 16;
    c.size_x = c.size_y = 0.5;
    c.center = Vec3(0, 1, 0);
    c.pin_mode = PinMode::Corners;
    // Implicit: stable at a step of a few milliseconds whatever the springs.
    c.integrator.kind = cloth::IntegratorKind::BackwardEuler;
    c.integrator.dt = 0.002;
    return c;
}

FluidDesc newFluid(const SceneDesc& s) {
    FluidDesc f;
    f.name = freeName(s, "fluid");
    EmitterDesc e;
    e.settings.kind = fluid::EmitterKind::Block;
    e.settings.spacing = 0.02;
    e.settings.min = Vec3(-0.1, 0.4, -0.1);
    e.settings.max = Vec3(0.1, 0.6, 0.1);
    f.emitters.push_back(e);
    f.settings.radius = 2 * e.settings.spacing;  // the usual 2 spacings
    f.settings.name = f.name;
    return f;
}

}  // namespace

bool canAddOrRemove(ObjectKind kind) {
    switch (kind) {
        case ObjectKind::Cloth:
        case ObjectKind::Fluid:
        case ObjectKind::Emitter:
        case ObjectKind::Obstacle:
        case ObjectKind::Light:
            return true;
        default:
            return false;
    }
}

ObjectRef addObject(SceneDesc& s, ObjectKind kind, int fluid) {
    switch (kind) {
        case ObjectKind::Cloth:
            s.cloths.push_back(newCloth(s));
            return {kind, int(s.cloths.size()) - 1};
        case ObjectKind::Fluid:
            s.fluids.push_back(newFluid(s));
            return {kind, int(s.fluids.size()) - 1};
        case ObjectKind::Emitter: {
            if (fluid < 0 || fluid >= int(s.fluids.size())) return {};
            auto& list = s.fluids[fluid].emitters;
            EmitterDesc e = newFluid(s).emitters.front();
            if (!list.empty()) e.settings.spacing = list.front().settings.spacing;
            list.push_back(e);
            int flat = 0;
            for (int f = 0; f <= fluid; ++f) flat += int(s.fluids[f].emitters.size());
            return {kind, flat - 1};
        }
        case ObjectKind::Obstacle: {
            ObstacleDesc o;
            o.name = freeName(s, "ground");
            o.shape = ObstacleShape::Plane;
            s.obstacles.push_back(o);
            return {kind, int(s.obstacles.size()) - 1};
        }
        case ObjectKind::Light:
            s.lights.push_back(LightDesc{});
            return {kind, int(s.lights.size()) - 1};
        default:
            return {};
    }
}

bool removeObject(SceneDesc& s, const ObjectRef& r) {
    auto erase = [&](auto& list) {
        if (r.index < 0 || r.index >= int(list.size())) return false;
        list.erase(list.begin() + r.index);
        return true;
    };
    switch (r.kind) {
        case ObjectKind::Cloth:
            return erase(s.cloths);
        case ObjectKind::Fluid:
            return erase(s.fluids);
        case ObjectKind::Obstacle:
            return erase(s.obstacles);
        case ObjectKind::Light:
            return erase(s.lights);
        case ObjectKind::Emitter: {
            int f = 0, e = 0;
            if (!locateEmitter(s, r.index, f, e)) return false;
            s.fluids[f].emitters.erase(s.fluids[f].emitters.begin() + e);
            return true;
        }
        default:
            return false;
    }
}

}  // namespace tomato::studio
