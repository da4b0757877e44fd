#include "scene/obstacles.h"

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "scene/mesh_import.h"
#include "scene/surface_maps.h"

namespace tomato {

namespace {

// The 12 outward-facing triangles of an axis-aligned box.
void boxTriangles(const Vec3& lo, const Vec3& hi, Vec3Array& v,
                  std::vector<std::array<Index, 3>>& t) {
    for (int k = 0; k < 8; ++k)
        v.push_back(
            Vec3(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z()));
    // Corner k has bit 0 = x, bit 1 = y, bit 2 = z; each face as two triangles, counter-
    // clockwise seen from outside.
    const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& f : faces) {
        t.push_back({f[0], f[1], f[2]});
        t.push_back({f[0], f[2], f[3]});
    }
}

}  // namespace

void tessellateSphere(const Vec3& c, Real r, Vec3Array& vertices,
                      std::vector<std::array<Index, 3>>& triangles) {
    const int slices = 48, stacks = 24;
    const Index base = Index(vertices.size());
    vertices.push_back(c + Vec3(0, r, 0));
    for (int i = 1; i < stacks; ++i) {
        const Real phi = std::numbers::pi * i / stacks;
        for (int j = 0; j < slices; ++j) {
            const Real theta = 2 * std::numbers::pi * j / slices;
            vertices.push_back(c + r * Vec3(std::sin(phi) * std::cos(theta), std::cos(phi),
                                            std::sin(phi) * std::sin(theta)));
        }
    }
    vertices.push_back(c - Vec3(0, r, 0));
    const Index south = Index(vertices.size()) - 1;
    auto ring = [&](int i, int j) { return base + 1 + (i - 1) * slices + (j % slices); };
    for (int j = 0; j < slices; ++j) triangles.push_back({base, ring(1, j + 1), ring(1, j)});
    for (int i = 1; i + 1 < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            triangles.push_back({ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)});
            triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)});
        }
    for (int j = 0; j < slices; ++j)
        triangles.push_back({south, ring(stacks - 1, j), ring(stacks - 1, j + 1)});
}

std::vector<Obstacle> buildObstacles(const SceneDesc& scene) {
    std::vector<Obstacle> out;
    out.reserve(scene.obstacles.size());
    for (const ObstacleDesc& d : scene.obstacles) {
        Obstacle o;
        o.name = d.name;
        o.shape = d.shape;
        o.min = d.min, o.max = d.max, o.inside = d.inside;
        o.point = d.point, o.normal = d.normal;
        o.center = d.center, o.radius = d.radius;
        o.static_friction = d.static_friction, o.dynamic_friction = d.dynamic_friction;
        switch (d.shape) {
            case ObstacleShape::Box:
                boxTriangles(d.min, d.max, o.vertices, o.triangles);
                break;
            case ObstacleShape::Plane:
                break;
            case ObstacleShape::Sphere:
                tessellateSphere(d.center, d.radius, o.vertices, o.triangles);
                break;
            case ObstacleShape::Mesh: {
                TriangleMesh m;
                try {
                    m = importMesh(resolveScenePath(scene, d.mesh));
                } catch (const InputError& e) {
                    throw e.locatedAt(d.where.at("mesh"), "obstacle \"" + d.name + "\": ");
                }
                for (const Vec3& p : m.vertices) o.vertices.push_back(d.scale * p + d.translate);
                for (const auto& t : m.triangles)
                    o.triangles.push_back({Index(t[0]), Index(t[1]), Index(t[2])});
                o.corner_uvs = std::move(m.corner_uvs);
                break;
            }
        }
        if (!d.maps.empty()) {
            const std::string who = "obstacle \"" + d.name + "\"";
            requireMapUvs(o.hasUvs(), d.where, who, d.mesh);
            o.map = loadSurfaceMap(scene, d.maps, d.where, who);
        }
        out.push_back(std::move(o));
    }
    return out;
}

}  // namespace tomato
