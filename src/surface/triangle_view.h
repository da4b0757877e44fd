#pragma once
// TriangleView: how membranes (cloths, obstacles) reach the surface stage (thesis ch. 7):
// positions and triangle indices only, never the objects that own them, so the surface
// module depends on spatial alone. The view points at the owner's arrays, which must
// outlive the call that reads it.
#include <vector>

#include "core/types.h"
#include "spatial/swept_triangles.h"

namespace tomato::surface {

struct TriangleView {
    const Vec3Array* positions = nullptr;
    const std::vector<spatial::TriangleIndices>* triangles = nullptr;
};

}  // namespace tomato::surface
