// An obstacle's parameters: its shape and the shape's dimensions, its friction, its
// composite map of a mesh (height, friction and holes, thesis 6.4 and 6.5) and its texture.
#include "property_tables.h"

namespace tomato::studio {

std::vector<PropertySpec> obstacleProperties() {
    using namespace spec;
    auto o = [](SceneDesc& s, int i) -> ObstacleDesc& { return s.obstacles[i]; };
    auto is = [](ObstacleShape shape) {
        return [shape](const SceneDesc& s, int i) { return s.obstacles[i].shape == shape; };
    };
    std::vector<PropertySpec> v;
    PropertySpec shape =
        choice<ObstacleShape>("shape", "shape", {"mesh", "box", "plane", "sphere"},
                              [=](SceneDesc& s, int i) -> ObstacleShape& { return o(s, i).shape; });
    // The fields of the other shapes go back to their defaults, as a scene file that
    // names this shape reads (so saving and reading it gives the same scene); the new
    // shape starts from usable dimensions where its own are still unset, so that the
    // switch itself validates (a mesh still needs its file).
    shape.set = [=](SceneDesc& s, int i, double x) {
        ObstacleDesc& d = o(s, i);
        d.shape = static_cast<ObstacleShape>(int(x));
        const ObstacleDesc def;
        if (d.shape != ObstacleShape::Mesh)
            d.mesh = def.mesh, d.scale = def.scale, d.translate = def.translate;
        if (d.shape != ObstacleShape::Box) d.min = def.min, d.max = def.max, d.inside = def.inside;
        if (d.shape != ObstacleShape::Plane) d.point = def.point, d.normal = def.normal;
        if (d.shape != ObstacleShape::Sphere) d.center = def.center, d.radius = def.radius;
        if (d.shape == ObstacleShape::Box && !(d.min.array() < d.max.array()).all()) {
            d.min = Vec3(-0.5, 0, -0.5);
            d.max = Vec3(0.5, 0.5, 0.5);
        }
        if (d.shape == ObstacleShape::Sphere && !(d.radius > 0)) d.radius = 0.25;
        if (d.shape == ObstacleShape::Plane && !(d.normal.norm() > 0)) d.normal = Vec3(0, 1, 0);
    };
    v.push_back(shape);
    v.push_back(when(text("mesh", "mesh file",
                          [=](SceneDesc& s, int i) -> std::string& { return o(s, i).mesh; }),
                     is(ObstacleShape::Mesh)));
    v.push_back(
        when(real("scale", "scale", [=](SceneDesc& s, int i) -> Real& { return o(s, i).scale; }),
             is(ObstacleShape::Mesh)));
    v.push_back(when(vector("translate", "translate (m)",
                            [=](SceneDesc& s, int i) -> Vec3& { return o(s, i).translate; }),
                     is(ObstacleShape::Mesh)));
    v.push_back(
        when(vector("min", "min (m)", [=](SceneDesc& s, int i) -> Vec3& { return o(s, i).min; }),
             is(ObstacleShape::Box)));
    v.push_back(
        when(vector("max", "max (m)", [=](SceneDesc& s, int i) -> Vec3& { return o(s, i).max; }),
             is(ObstacleShape::Box)));
    v.push_back(when(flag("inside", "inside (a tank)",
                          [=](SceneDesc& s, int i) -> bool& { return o(s, i).inside; }),
                     is(ObstacleShape::Box)));
    v.push_back(when(
        vector("point", "point (m)", [=](SceneDesc& s, int i) -> Vec3& { return o(s, i).point; }),
        is(ObstacleShape::Plane)));
    v.push_back(when(
        vector("normal", "normal", [=](SceneDesc& s, int i) -> Vec3& { return o(s, i).normal; }),
        is(ObstacleShape::Plane)));
    v.push_back(when(vector("center", "center (m)",
                            [=](SceneDesc& s, int i) -> Vec3& { return o(s, i).center; }),
                     is(ObstacleShape::Sphere)));
    v.push_back(when(
        real("radius", "radius (m)", [=](SceneDesc& s, int i) -> Real& { return o(s, i).radius; }),
        is(ObstacleShape::Sphere)));
    v.push_back(real("friction", "static friction",
                     [=](SceneDesc& s, int i) -> Real& { return o(s, i).static_friction; }));
    v.push_back(real("friction", "dynamic friction",
                     [=](SceneDesc& s, int i) -> Real& { return o(s, i).dynamic_friction; }));
    v.push_back(when(text("maps", "maps (composite PNG)",
                          [=](SceneDesc& s, int i) -> std::string& { return o(s, i).maps.file; }),
                     is(ObstacleShape::Mesh)));
    v.push_back(when(real("maps", "map height at red 255 (m)",
                          [=](SceneDesc& s, int i) -> Real& { return o(s, i).maps.height; }),
                     is(ObstacleShape::Mesh)));
    v.push_back(text("texture", "texture (PNG)",
                     [=](SceneDesc& s, int i) -> std::string& { return o(s, i).texture; }));
    return v;
}

}  // namespace tomato::studio
