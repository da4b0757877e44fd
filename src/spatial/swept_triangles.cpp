#include "spatial/swept_triangles.h"

#include "core/error.h"

namespace tomato::spatial {

Index SweptTriangles::add(const Vec3Array& x_start, const Vec3Array& x_end,
                          const std::vector<TriangleIndices>& triangles, Real epsilon) {
    if (x_start.size() != x_end.size())
        throw InputError("swept triangles: start and end positions differ in size (" +
                         std::to_string(x_start.size()) + " vs " + std::to_string(x_end.size()) +
                         ")");
    const Index first = count();
    const Index n = Index(x_start.size());
    // One exact allocation instead of doubling from empty: the copies of a growing vector
    // touch twice the pages, and on the first step every fresh page is a page fault.
    boxes_.reserve(boxes_.size() + triangles.size());
    for (const TriangleIndices& t : triangles) {
        AABB box;
        for (Index v : t) {
            if (v < 0 || v >= n)
                throw InputError("swept triangles: vertex index " + std::to_string(v) +
                                 " out of range [0, " + std::to_string(n) + ")");
            box.expand(x_start[v]);
            box.expand(x_end[v]);
        }
        box.inflate(epsilon);
        boxes_.push_back(box);
    }
    return first;
}

Index SweptTriangles::addStatic(const Vec3Array& x, const std::vector<TriangleIndices>& triangles,
                                Real epsilon) {
    if (count() != static_count_)
        throw InputError(
            "swept triangles: static triangles must be added before the step's moving ones");
    const Index first = add(x, x, triangles, epsilon);
    static_count_ = count();
    ++version_;
    return first;
}

Index SweptTriangles::addBox(const AABB& box) {
    boxes_.push_back(box);
    return count() - 1;
}

}  // namespace tomato::spatial
