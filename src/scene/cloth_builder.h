#pragma once
// Turns a ClothDesc into a cloth::Cloth: a generated grid or an imported mesh (scaled,
// then translated), its pinned vertices, material and integrator. Every InputError that
// leaves here is located in the scene: at the `mesh` keyword (naming the mesh file) for
// a bad or unreadable mesh, at `pin` for a bad pin, at the cloth's name otherwise, and
// names the cloth, so a user knows which statement of which file to fix.
#include "cloth/cloth.h"
#include "scene/scene_desc.h"

namespace tomato {

cloth::ClothMesh buildClothMesh(const SceneDesc& scene, const ClothDesc& desc);
std::vector<Index> pinnedVertices(const ClothDesc& desc, Index vertex_count);
cloth::Cloth buildCloth(const SceneDesc& scene, const ClothDesc& desc);
// The same from a mesh buildClothMesh returned: runs that differ only in their
// integrator (`tomato study`) read the mesh file once.
cloth::Cloth buildCloth(const ClothDesc& desc, cloth::ClothMesh mesh);

}  // namespace tomato
