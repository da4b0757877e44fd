#include "scene/fluid_builder.h"

namespace tomato {

fluid::FluidSettings fluidSettings(const FluidDesc& d) {
    fluid::FluidSettings s = d.settings;
    s.name = d.name;
    return s;
}

std::vector<fluid::EmitterSettings> fluidEmitters(const FluidDesc& d) {
    std::vector<fluid::EmitterSettings> out;
    out.reserve(d.emitters.size());
    for (const EmitterDesc& e : d.emitters) out.push_back(e.settings);
    return out;
}

std::vector<fluid::Boundary> fluidBoundaries(const std::vector<Obstacle>& obstacles) {
    std::vector<fluid::Boundary> out;
    for (const Obstacle& o : obstacles) {
        // A mapped mesh (thesis sec. 6.4) is met through the contact stage alone, as a
        // cloth is: its holes must let the liquid through, which sampled boundary
        // particles and the fluid's own swept test would not, and its friction and height
        // act on the contacts there.
        if (o.map) continue;
        fluid::Boundary b;
        b.name = o.name;
        switch (o.shape) {
            case ObstacleShape::Box:
                b.kind = fluid::Boundary::Kind::Box;
                b.min = o.min;
                b.max = o.max;
                b.inside = o.inside;
                break;
            case ObstacleShape::Plane:
                b.kind = fluid::Boundary::Kind::Plane;
                b.point = o.point;
                b.normal = o.normal;
                break;
            case ObstacleShape::Sphere:  // sampled from its triangles, as a mesh
            case ObstacleShape::Mesh:
                b.kind = fluid::Boundary::Kind::Mesh;
                b.vertices = o.vertices;
                for (const auto& t : o.triangles)
                    b.triangles.push_back(Vec3i(int(t[0]), int(t[1]), int(t[2])));
                break;
        }
        out.push_back(std::move(b));
    }
    return out;
}

std::unique_ptr<fluid::Fluid> buildFluid(const FluidDesc& desc,
                                         const std::vector<Obstacle>& obstacles,
                                         spatial::NeighbourSearch* search) {
    try {
        return std::make_unique<fluid::Fluid>(fluidSettings(desc), fluidEmitters(desc),
                                              fluidBoundaries(obstacles), search);
    } catch (const InputError& e) {
        // Errors from the fluid module name the fluid but carry no location: put them at
        // the fluid's name in the scene file.
        throw e.locatedAt(desc.where.loc, "");
    }
}

}  // namespace tomato
