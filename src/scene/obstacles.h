#pragma once
// Obstacles at run time: the static geometry of the World, shared by every cloth and
// every fluid (docs/architecture.md "The pipeline"). Each obstacle keeps its analytic shape (box,
// plane, sphere: exact distances and normals for the fluid's walls and, later, the
// contact stage) and, where it is bounded, its triangles in world space (box faces, a
// tessellated sphere, an imported mesh), which the World registers as static triangles
// in its hierarchical hash for the broad phase. Built once from the SceneDesc; nothing
// changes them during a run.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "contact/surface_map.h"
#include "core/types.h"
#include "scene/mesh_import.h"
#include "scene/scene_desc.h"

namespace tomato {

struct Obstacle {
    std::string name;
    ObstacleShape shape = ObstacleShape::Plane;
    // Analytic shapes (as in ObstacleDesc); meshes have none.
    Vec3 min = Vec3::Zero(), max = Vec3::Zero();        // Box
    bool inside = false;                                // Box: things stay inside it
    Vec3 point = Vec3::Zero(), normal = Vec3(0, 1, 0);  // Plane: free side along normal
    Vec3 center = Vec3::Zero();                         // Sphere
    Real radius = 0;
    // Triangles in world space; empty for a plane (unbounded).
    Vec3Array vertices;
    std::vector<std::array<Index, 3>> triangles;
    // An imported mesh's texture coordinates per triangle corner (scene/mesh_import.h);
    // empty for the analytic shapes and for a file without UVs.
    std::vector<CornerUvs> corner_uvs;
    bool hasUvs() const { return !corner_uvs.empty(); }
    Real static_friction = 0, dynamic_friction = 0;
    // Its `maps` (a mesh with UVs; thesis sec. 6.4), decoded; null when it has none.
    std::shared_ptr<const contact::SurfaceMap> map;
};

// Every obstacle of the scene; an unreadable mesh is an InputError located at the
// obstacle's `mesh` keyword and naming the obstacle.
std::vector<Obstacle> buildObstacles(const SceneDesc& scene);

// A UV sphere (48 x 24 facets) whose chords stay well inside one SPH radius of the true
// surface for the sizes scenes use.
void tessellateSphere(const Vec3& center, Real radius, Vec3Array& vertices,
                      std::vector<std::array<Index, 3>>& triangles);

}  // namespace tomato
