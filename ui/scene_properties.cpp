#include "scene_properties.h"

#include <map>

#include "property_tables.h"
#include "scene/scene_validation.h"
#include "scene/scene_writer.h"

namespace tomato::studio {

namespace {

Provenance* provenanceOf(SceneDesc& s, const ObjectRef& r) {
    switch (r.kind) {
        case ObjectKind::Scene:
            return &s.where;
        case ObjectKind::Cloth:
            return &s.cloths[r.index].where;
        case ObjectKind::Fluid:
            return &s.fluids[r.index].where;
        case ObjectKind::Emitter:
            return &emitterAt(s, r.index).where;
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
        {ObjectKind::Scene, sceneProperties()},       {ObjectKind::Cloth, clothProperties()},
        {ObjectKind::Fluid, fluidProperties()},       {ObjectKind::Emitter, emitterProperties()},
        {ObjectKind::Obstacle, obstacleProperties()}, {ObjectKind::Camera, cameraProperties()},
        {ObjectKind::Light, lightProperties()},       {ObjectKind::Output, outputProperties()},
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
        case ObjectKind::Emitter: {
            int f = 0, e = 0;
            return locateEmitter(s, r.index, f, e);
        }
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
        case ObjectKind::Emitter: {
            int f = 0, e = 0;
            locateEmitter(s, r.index, f, e);
            return std::string(fluid::emitterName(s.fluids[f].emitters[e].settings.kind)) + " " +
                   std::to_string(e + 1) + " of fluid " + quoteString(s.fluids[f].name);
        }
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
