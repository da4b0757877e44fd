#pragma once
// The broad-phase input shared by the hierarchical and the uniform hash (thesis sec.
// 5.3.3.1): each triangle as the axis-aligned box of the prism it sweeps over one step,
// from its vertices at t to its vertices at t + dt (linear motion assumed), enlarged by
// epsilon so that a particle on a voxel border rounded to the other side still meets it.
// And the output: candidate (particle or vertex, triangle) pairs for the narrow phase.
#include <array>
#include <cstdint>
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

// What both hashes apply to a triangle met in a cell that a point's path crosses, before
// emitting the pair (the same rule in both, so that bench hash compares like with like):
//  - the box of the path (start to end) must overlap the triangle's swept box: a
//    segment that meets the box lies partly inside it, so no true contact is dropped;
//  - a cloth vertex is never a candidate for a triangle it belongs to (its own
//    triangles move with it; self-contact of a triangle with its corner is meaningless).
struct PathFilter {
    const std::vector<TriangleIndices>* own = nullptr;  // the vertices' mesh, or none
    Index first_own = 0;                                // global id of own->front()

    bool isOwn(Index point, Index triangle) const {
        if (own == nullptr) return false;
        const Index k = triangle - first_own;
        if (k < 0 || k >= Index(own->size())) return false;
        const TriangleIndices& t = (*own)[std::size_t(k)];
        return t[0] == point || t[1] == point || t[2] == point;
    }
};

// Closed overlap of the path box [lo, hi] with a triangle's box, as three intervals.
inline bool pathMeetsBox(const Vec3& lo, const Vec3& hi, const AABB& box) {
    return lo.x() <= box.max.x() && box.min.x() <= hi.x() && lo.y() <= box.max.y() &&
           box.min.y() <= hi.y() && lo.z() <= box.max.z() && box.min.z() <= hi.z();
}

// Static obstacles (a real feature for unmoving boundaries; not in the thesis, which
// re-inserts everything every step): triangles added with addStatic() keep the first
// ids, their boxes survive clear() (the per-step reset), and the hashes keep their cells
// from step to step until the static set changes (version()) or their tables change.
class SweptTriangles {
  public:
    // The per-step reset: drops the moving triangles, keeps the static ones.
    void clear() { boxes_.resize(std::size_t(static_count_)); }
    // Appends one unmoving mesh (positions x) as static triangles, before any moving
    // triangle of the step (throws otherwise); returns the global id of its first triangle.
    Index addStatic(const Vec3Array& x, const std::vector<TriangleIndices>& triangles,
                    Real epsilon);
    // Removes every triangle, static ones included.
    void clearStatic() {
        boxes_.clear();
        static_count_ = 0;
        ++version_;
    }
    Index staticCount() const { return static_count_; }
    // Changes whenever the static set changes.
    std::uint64_t version() const { return version_; }
    // Appends one mesh's triangles; returns the global id of its first triangle (ids of
    // several meshes follow one another). x_start/x_end: vertex positions at t and t + dt.
    Index add(const Vec3Array& x_start, const Vec3Array& x_end,
              const std::vector<TriangleIndices>& triangles, Real epsilon);
    // Appends one box directly (an element other than a triangle, or a precomputed box).
    Index addBox(const AABB& box);
    const std::vector<AABB>& boxes() const { return boxes_; }
    Index count() const { return Index(boxes_.size()); }
    std::size_t memoryBytes() const { return boxes_.capacity() * sizeof(AABB); }

  private:
    std::vector<AABB> boxes_;
    Index static_count_ = 0;
    std::uint64_t version_ = 0;
};

}  // namespace tomato::spatial
