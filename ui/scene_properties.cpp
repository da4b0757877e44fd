#include "scene_properties.h"

#include <map>

#include "scene/scene_validation.h"
#include "scene/scene_writer.h"

namespace tomato::studio {

namespace {

using Type = PropertySpec::Type;

template <class E>
std::vector<std::string> enumNames(std::initializer_list<E> values) {
    std::vector<std::string> out;
    for (E v : values) out.emplace_back(cloth::toString(v));
    return out;
}

PropertySpec real(std::string key, std::string label, std::function<Real&(SceneDesc&, int)> field) {
    PropertySpec p;
    p.key = std::move(key);
    p.label = std::move(label);
    p.get = [field](const SceneDesc& s, int i) {
        return field(const_cast<SceneDesc&>(s), i);  // read only
    };
    p.set = [field](SceneDesc& s, int i, double v) { field(s, i) = v; };
    return p;
}

std::vector<PropertySpec> clothProperties() {
    using cloth::DampingModel;
    using cloth::IntegratorKind;
    auto mat = [](SceneDesc& s, int i) -> cloth::Material& { return s.cloths[i].material; };
    auto integ = [](SceneDesc& s, int i) -> cloth::IntegratorSettings& {
        return s.cloths[i].integrator;
    };
    std::vector<PropertySpec> v;
    v.push_back(
        real("mass", "mass (kg)", [=](SceneDesc& s, int i) -> Real& { return mat(s, i).mass; }));
    v.push_back(real("stretch", "stretch (N/m)",
                     [=](SceneDesc& s, int i) -> Real& { return mat(s, i).stretch; }));
    v.push_back(real("shear", "shear (N/m)",
                     [=](SceneDesc& s, int i) -> Real& { return mat(s, i).shear; }));
    v.push_back(
        real("bend", "bend (N/m)", [=](SceneDesc& s, int i) -> Real& { return mat(s, i).bend; }));
    PropertySpec model;
    model.key = "damping";
    model.label = "damping model";
    model.type = Type::Choice;
    model.choices = enumNames(
        {DampingModel::None, DampingModel::Spring, DampingModel::Point, DampingModel::Projected});
    model.get = [](const SceneDesc& s, int i) {
        return double(static_cast<int>(s.cloths[i].material.damping_model));
    };
    model.set = [](SceneDesc& s, int i, double v) {
        s.cloths[i].material.damping_model = static_cast<DampingModel>(static_cast<int>(v));
    };
    v.push_back(model);
    v.push_back(real("damping", "damping (N s/m)",
                     [=](SceneDesc& s, int i) -> Real& { return mat(s, i).damping; }));
    v.push_back(real("air_friction", "air friction (N s/m)",
                     [=](SceneDesc& s, int i) -> Real& { return mat(s, i).air_friction; }));
    PropertySpec kind;
    kind.key = "integrator";
    kind.label = "integrator";
    kind.type = Type::Choice;
    kind.choices = enumNames({IntegratorKind::ForwardEuler, IntegratorKind::SymplecticEuler,
                              IntegratorKind::Verlet, IntegratorKind::RK4,
                              IntegratorKind::BackwardEuler, IntegratorKind::BDF2});
    kind.get = [](const SceneDesc& s, int i) {
        return double(static_cast<int>(s.cloths[i].integrator.kind));
    };
    kind.set = [](SceneDesc& s, int i, double v) {
        s.cloths[i].integrator.kind = static_cast<IntegratorKind>(static_cast<int>(v));
    };
    v.push_back(kind);
    v.push_back(real("dt", "dt (s)", [=](SceneDesc& s, int i) -> Real& { return integ(s, i).dt; }));
    v.push_back(real("filter", "filter lambda",
                     [=](SceneDesc& s, int i) -> Real& { return integ(s, i).filter; }));
    return v;
}

std::vector<PropertySpec> fluidProperties() {
    auto set = [](SceneDesc& s, int i) -> fluid::FluidSettings& { return s.fluids[i].settings; };
    std::vector<PropertySpec> v;
    PropertySpec solver;
    solver.key = "solver";
    solver.label = "solver";
    solver.type = Type::Choice;
    for (auto k : {fluid::SolverKind::SPH, fluid::SolverKind::Clavet, fluid::SolverKind::DFSPH})
        solver.choices.emplace_back(fluid::solverName(k));
    solver.get = [](const SceneDesc& s, int i) {
        return double(static_cast<int>(s.fluids[i].settings.solver));
    };
    solver.set = [](SceneDesc& s, int i, double x) {
        s.fluids[i].settings.solver = static_cast<fluid::SolverKind>(static_cast<int>(x));
    };
    v.push_back(solver);
    v.push_back(real("rest_density", "rest density (kg/m3)",
                     [=](SceneDesc& s, int i) -> Real& { return set(s, i).rest_density; }));
    v.push_back(real("stiffness", "stiffness (m2/s2)",
                     [=](SceneDesc& s, int i) -> Real& { return set(s, i).stiffness; }));
    v.push_back(real("viscosity", "viscosity (Pa s)",
                     [=](SceneDesc& s, int i) -> Real& { return set(s, i).viscosity; }));
    v.push_back(real("radius", "radius (m)",
                     [=](SceneDesc& s, int i) -> Real& { return set(s, i).radius; }));
    v.push_back(real("dt", "dt (s)", [=](SceneDesc& s, int i) -> Real& { return set(s, i).dt; }));
    return v;
}

std::vector<PropertySpec> cameraProperties() {
    std::vector<PropertySpec> v;
    const char* axes[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
        v.push_back(real("eye", std::string("eye ") + axes[a],
                         [a](SceneDesc& s, int) -> Real& { return s.camera->eye[a]; }));
    for (int a = 0; a < 3; ++a)
        v.push_back(real("target", std::string("target ") + axes[a],
                         [a](SceneDesc& s, int) -> Real& { return s.camera->target[a]; }));
    v.push_back(
        real("fov", "fov (degrees)", [](SceneDesc& s, int) -> Real& { return s.camera->fov; }));
    return v;
}

std::vector<PropertySpec> sceneProperties() {
    std::vector<PropertySpec> v;
    v.push_back(
        real("duration", "duration (s)", [](SceneDesc& s, int) -> Real& { return s.duration; }));
    v.push_back(real("fps", "fps", [](SceneDesc& s, int) -> Real& { return s.fps; }));
    return v;
}

Provenance* provenanceOf(SceneDesc& s, const ObjectRef& r) {
    switch (r.kind) {
        case ObjectKind::Scene:
            return &s.where;
        case ObjectKind::Cloth:
            return &s.cloths[r.index].where;
        case ObjectKind::Fluid:
            return &s.fluids[r.index].where;
        case ObjectKind::Obstacle:
            return &s.obstacles[r.index].where;
        case ObjectKind::Camera:
            return s.camera ? &s.camera->where : nullptr;
        case ObjectKind::Light:
            return &s.lights[r.index].where;
        case ObjectKind::Output:
            return &s.output.where;
    }
    return nullptr;
}

// Marks validation diagnostics about the edited object: its keywords point at "#key".
const std::string kFieldMark = "#studio-field:";

}  // namespace

const std::vector<PropertySpec>& propertiesOf(ObjectKind kind) {
    static const std::map<ObjectKind, std::vector<PropertySpec>> table = {
        {ObjectKind::Scene, sceneProperties()},
        {ObjectKind::Cloth, clothProperties()},
        {ObjectKind::Fluid, fluidProperties()},
        {ObjectKind::Camera, cameraProperties()},
    };
    static const std::vector<PropertySpec> none;
    auto it = table.find(kind);
    return it == table.end() ? none : it->second;
}

const PropertySpec* findProperty(ObjectKind kind, const std::string& label) {
    for (const auto& p : propertiesOf(kind))
        if (p.label == label) return &p;
    return nullptr;
}

bool exists(const SceneDesc& s, const ObjectRef& r) {
    switch (r.kind) {
        case ObjectKind::Scene:
        case ObjectKind::Output:
            return true;
        case ObjectKind::Cloth:
            return r.index >= 0 && r.index < int(s.cloths.size());
        case ObjectKind::Fluid:
            return r.index >= 0 && r.index < int(s.fluids.size());
        case ObjectKind::Obstacle:
            return r.index >= 0 && r.index < int(s.obstacles.size());
        case ObjectKind::Camera:
            return s.camera.has_value();
        case ObjectKind::Light:
            return r.index >= 0 && r.index < int(s.lights.size());
    }
    return false;
}

std::string displayName(const SceneDesc& s, const ObjectRef& r) {
    switch (r.kind) {
        case ObjectKind::Scene:
            return "scene " + quoteString(s.name);
        case ObjectKind::Cloth:
            return "cloth " + quoteString(s.cloths[r.index].name);
        case ObjectKind::Fluid:
            return "fluid " + quoteString(s.fluids[r.index].name);
        case ObjectKind::Obstacle:
            return "obstacle " + quoteString(s.obstacles[r.index].name);
        case ObjectKind::Camera:
            return "camera";
        case ObjectKind::Light:
            return "light " + std::to_string(r.index + 1);
        case ObjectKind::Output:
            return "output";
    }
    return "";
}

FieldFindings validateForEditor(const SceneDesc& scene, const ObjectRef& ref) {
    SceneDesc s = scene;
    FieldFindings out;
    Provenance* p = exists(s, ref) ? provenanceOf(s, ref) : nullptr;
    if (p) {
        // Point the object and each of its keywords at a mark, so that the findings
        // about this object can be told apart by key from those about the rest.
        p->loc = SourceLocation{kFieldMark, 0, 0};
        for (auto& [key, loc] : p->keys) loc = SourceLocation{kFieldMark + key, 0, 0};
        for (const auto& spec : propertiesOf(ref.kind))
            p->keys[spec.key] = SourceLocation{kFieldMark + spec.key, 0, 0};
    }
    for (const Diagnostic& d : validateScene(s, Unavailable::Accept)) {
        if (d.where.file.rfind(kFieldMark, 0) == 0)
            out.by_key.emplace_back(d.where.file.substr(kFieldMark.size()), d.message);
        else
            out.other.push_back(d.str());
    }
    return out;
}

}  // namespace tomato::studio
