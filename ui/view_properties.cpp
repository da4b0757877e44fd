// The scene's own parameters, its camera and its lights.
#include "property_tables.h"

namespace tomato::studio {

std::vector<PropertySpec> sceneProperties() {
    using namespace spec;
    std::vector<PropertySpec> v;
    v.push_back(
        real("duration", "duration (s)", [](SceneDesc& s, int) -> Real& { return s.duration; }));
    v.push_back(real("fps", "fps", [](SceneDesc& s, int) -> Real& { return s.fps; }));
    v.push_back(
        vector("gravity", "gravity (m/s2)", [](SceneDesc& s, int) -> Vec3& { return s.gravity; }));
    return v;
}

std::vector<PropertySpec> cameraProperties() {
    using namespace spec;
    std::vector<PropertySpec> v;
    v.push_back(vector("eye", "eye (m)", [](SceneDesc& s, int) -> Vec3& { return s.camera->eye; }));
    v.push_back(vector("target", "target (m)",
                       [](SceneDesc& s, int) -> Vec3& { return s.camera->target; }));
    v.push_back(vector("up", "up", [](SceneDesc& s, int) -> Vec3& { return s.camera->up; }));
    v.push_back(
        real("fov", "fov (degrees)", [](SceneDesc& s, int) -> Real& { return s.camera->fov; }));
    return v;
}

std::vector<PropertySpec> lightProperties() {
    using namespace spec;
    std::vector<PropertySpec> v;
    v.push_back(vector("position", "position (m)",
                       [](SceneDesc& s, int i) -> Vec3& { return s.lights[i].position; }));
    v.push_back(real("intensity", "intensity",
                     [](SceneDesc& s, int i) -> Real& { return s.lights[i].intensity; }));
    v.push_back(vector("color", "color (r g b)",
                       [](SceneDesc& s, int i) -> Vec3& { return s.lights[i].color; }));
    return v;
}

}  // namespace tomato::studio
