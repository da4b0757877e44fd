#include "scene/fluid_builder.h"

#include <cmath>
#include <numbers>

#include "scene/mesh_import.h"

namespace tomato {

namespace {

// A UV sphere fine enough that its chords stay well inside one SPH radius of the
// true surface for the sizes scenes use (48 x 24 facets).
void tessellateSphere(const Vec3& c, Real r, fluid::Boundary& b) {
    const int slices = 48, stacks = 24;
    b.vertices.push_back(c + Vec3(0, r, 0));
    for (int i = 1; i < stacks; ++i) {
        const Real phi = std::numbers::pi * i / stacks;
        for (int j = 0; j < slices; ++j) {
            const Real theta = 2 * std::numbers::pi * j / slices;
            b.vertices.push_back(c + r * Vec3(std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta)));
        }
    }
    b.vertices.push_back(c - Vec3(0, r, 0));
    const int south = int(b.vertices.size()) - 1;
    auto ring = [&](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
    for (int j = 0; j < slices; ++j) b.triangles.push_back(Vec3i(0, ring(1, j + 1), ring(1, j)));
    for (int i = 1; i + 1 < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            b.triangles.push_back(Vec3i(ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)));
            b.triangles.push_back(Vec3i(ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)));
        }
    for (int j = 0; j < slices; ++j) b.triangles.push_back(Vec3i(south, ring(stacks - 1, j), ring(stacks - 1, j + 1)));
}

std::vector<Diagnostic> locate(const InputError& e, const SourceLocation& at, const std::string& prefix) {
    std::vector<Diagnostic> ds;
    for (const auto& d : e.diagnostics()) ds.push_back({at, prefix + d.message});
    return ds;
}

}  // namespace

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

std::vector<fluid::Boundary> fluidBoundaries(const SceneDesc& scene) {
    std::vector<fluid::Boundary> out;
    for (const ObstacleDesc& o : scene.obstacles) {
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
            case ObstacleShape::Sphere:
                b.kind = fluid::Boundary::Kind::Mesh;
                tessellateSphere(o.center, o.radius, b);
                break;
            case ObstacleShape::Mesh: {
                b.kind = fluid::Boundary::Kind::Mesh;
                TriangleMesh m;
                try {
                    m = importMesh(resolveScenePath(scene, o.mesh));
                } catch (const InputError& e) {
                    throw InputError(locate(e, o.where.at("mesh"), "obstacle \"" + o.name + "\": "));
                }
                for (const Vec3& p : m.vertices) b.vertices.push_back(o.scale * p + o.translate);
                for (const auto& t : m.triangles) b.triangles.push_back(Vec3i(t[0], t[1], t[2]));
                break;
            }
        }
        out.push_back(std::move(b));
    }
    return out;
}

std::unique_ptr<fluid::Fluid> buildFluid(const SceneDesc& scene, const FluidDesc& desc) {
    try {
        return std::make_unique<fluid::Fluid>(fluidSettings(desc), fluidEmitters(desc), fluidBoundaries(scene));
    } catch (const InputError& e) {
        // Errors from the fluid module name the fluid but carry no location: put them at
        // the fluid's name in the scene file.
        bool located = false;
        for (const auto& d : e.diagnostics()) located = located || d.where.line > 0;
        if (located) throw;
        throw InputError(locate(e, desc.where.loc, ""));
    }
}

}  // namespace tomato
