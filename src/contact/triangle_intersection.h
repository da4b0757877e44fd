#pragma once
// Whether two triangles intersect (Möller, "A fast triangle-triangle intersection test",
// 1997): the independent check of the cloth contact (thesis sec. 6.2's guarantee, no
// membrane crossed): at each frame end the report counts the pairs of non-adjacent cloth
// triangles that intersect (docs/contact.md "Self-contact"). Its own code path: no CCD.
#include <array>
#include <vector>

#include "core/types.h"

namespace tomato::contact {

// Closed triangles: touching counts as intersecting. Coplanar triangles are tested in
// their plane.
bool trianglesIntersect(const Vec3& v0, const Vec3& v1, const Vec3& v2, const Vec3& u0,
                        const Vec3& u1, const Vec3& u2);

// One cloth's mesh at some positions, for counting intersections.
struct TriangleMeshView {
    const Vec3Array* positions = nullptr;
    const std::vector<std::array<Index, 3>>* triangles = nullptr;
};

// The intersecting pairs of triangles of meshes[k] with themselves (only where
// self[k]; triangles that share a vertex are adjacent and never counted) and with the
// other meshes; per mesh, the pairs it takes part in (a pair of two meshes counts for
// both). Broad phase: spatial/box_pairs.h.
std::vector<long long> countIntersections(const std::vector<TriangleMeshView>& meshes,
                                          const std::vector<char>& self);

}  // namespace tomato::contact
