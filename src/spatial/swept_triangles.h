#pragma once
// The broad-phase input shared by the hierarchical and the uniform hash (thesis sec.
// 5.3.3.1): each triangle as the axis-aligned box of the prism it sweeps over one step,
// from its vertices at t to its vertices at t + dt (linear motion assumed), enlarged by
// epsilon so that a particle on a voxel border rounded to the other side still meets it.
// And the output: candidate (particle or vertex, triangle) pairs for the narrow phase.
#include <array>
#include <vector>

#include "core/aabb.h"
#include "core/types.h"

namespace tomato::spatial {

using TriangleIndices = std::array<Index, 3>;

// One broad-phase candidate: point `point` (a particle or a cloth vertex, in the
// caller's indexing of the array it passed) may hit triangle `triangle` (global id, as
// returned by SweptTriangles::add) during the step.
struct CandidatePair {
    Index point;
    Index triangle;
    bool operator==(const CandidatePair&) const = default;
};

class SweptTriangles {
public:
    void clear() { boxes_.clear(); }
    // Appends one mesh's triangles; returns the global id of its first triangle (ids of
    // several meshes follow one another). xStart/xEnd: vertex positions at t and t + dt.
    Index add(const Vec3Array& xStart, const Vec3Array& xEnd, const std::vector<TriangleIndices>& triangles,
              Real epsilon);
    // Appends one box directly (an element other than a triangle, or a precomputed box).
    Index addBox(const AABB& box);
    const std::vector<AABB>& boxes() const { return boxes_; }
    Index count() const { return Index(boxes_.size()); }
    std::size_t memoryBytes() const { return boxes_.capacity() * sizeof(AABB); }

private:
    std::vector<AABB> boxes_;
};

}  // namespace tomato::spatial
