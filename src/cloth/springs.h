#pragma once
// Spring topology of a mass-spring cloth (thesis 9.2, eq. 9.7; Choi-Ko grid structure,
// sec. 4.4.2.2). Rest lengths come from the rest positions.
//
// Grid (ClothMesh::isGrid): structural springs to the 4 neighbours (Material::stretch),
// shear springs along both diagonals of every quad (Material::shear) and bend springs to
// the vertices two apart along i and j (Material::bend).
// Arbitrary triangle mesh: every edge is a stretch spring; across every interior edge
// (shared by two triangles) the two opposite vertices are joined by a bend spring. A
// triangle mesh has no separate shear springs: its edges already resist in-plane shear
// (a triangle is rigid in its plane), so Material::shear is not used for meshes.
// Pairs are unique; a bend pair that is already an edge is not added twice.
#include <vector>

#include "cloth/cloth_mesh.h"
#include "cloth/cloth_settings.h"

namespace tomato::cloth {

enum class SpringKind { Structural, Shear, Bend };

struct Spring {
    Index i = 0, j = 0;
    Real rest = 0;       // rest length L, m (may be 0: see spring_force.h)
    Real stiffness = 0;  // k, N/m
    SpringKind kind = SpringKind::Structural;
};

std::vector<Spring> buildSprings(const ClothMesh& mesh, const Material& material);

}  // namespace tomato::cloth
