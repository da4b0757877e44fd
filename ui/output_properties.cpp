// The output block: which files each frame writes (OBJ, PLY, PNG, RIB, the fluid
// surface) and how PNG frames and the surface are made.
#include "property_tables.h"

namespace tomato::studio {

std::vector<PropertySpec> outputProperties() {
    using namespace spec;
    auto png = [](const SceneDesc& s, int) { return s.output.png; };
    std::vector<PropertySpec> v;
    v.push_back(flag("obj", "OBJ cloths", [](SceneDesc& s, int) -> bool& { return s.output.obj; }));
    v.push_back(
        flag("ply", "PLY particles", [](SceneDesc& s, int) -> bool& { return s.output.ply; }));
    v.push_back(flag("png", "PNG frames", [](SceneDesc& s, int) -> bool& { return s.output.png; }));
    v.push_back(when(
        integer("png", "PNG width", [](SceneDesc& s, int) -> int& { return s.output.png_width; }),
        png));
    v.push_back(when(
        integer("png", "PNG height", [](SceneDesc& s, int) -> int& { return s.output.png_height; }),
        png));
    v.push_back(
        choice<ClothColor>("color", "cloth colour", {"plain", "velocity"},
                           [](SceneDesc& s, int) -> ClothColor& { return s.output.cloth_color; }));
    v.push_back(choice<ParticleColor>(
        "particles", "particle colour", {"speed", "density", "pressure"},
        [](SceneDesc& s, int) -> ParticleColor& { return s.output.particle_color; }));
    v.push_back(flag("rib", "RIB frames", [](SceneDesc& s, int) -> bool& { return s.output.rib; }));
    v.push_back(flag("surface", "fluid surface",
                     [](SceneDesc& s, int) -> bool& { return s.output.surface; }));
    auto surface = [](const SceneDesc& s, int) { return s.output.surface; };
    v.push_back(when(real("resolution", "surface resolution (m)",
                          [](SceneDesc& s, int) -> Real& { return s.output.surface_resolution; }),
                     surface));
    v.push_back(when(flag("visibility", "visibility correction",
                          [](SceneDesc& s, int) -> bool& { return s.output.visibility; }),
                     surface));
    v.push_back(when(choice<SurfaceField>(
                         "field", "surface field", {"zhu_bridson", "thesis"},
                         [](SceneDesc& s, int) -> SurfaceField& { return s.output.surface_field; }),
                     surface));
    return v;
}

}  // namespace tomato::studio
