#pragma once
// Turns a ClothDesc into a cloth::Cloth: a generated grid or an imported mesh (scaled,
// then translated), its pinned vertices, material and integrator. Errors that need the
// geometry (a pin index past a mesh's vertex count) are InputErrors located at the
// scene keyword.
#include "cloth/cloth.h"
#include "scene/scene_desc.h"

namespace tomato {

cloth::ClothMesh buildClothMesh(const SceneDesc& scene, const ClothDesc& desc);
std::vector<Index> pinnedVertices(const ClothDesc& desc, Index vertex_count);
cloth::Cloth buildCloth(const SceneDesc& scene, const ClothDesc& desc);

}  // namespace tomato
