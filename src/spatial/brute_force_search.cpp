#include "spatial/brute_force_search.h"

#include "spatial/distance.h"

namespace tomato::spatial {

void BruteForceSearch::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    const Index n = Index(points.size());
    const Real r2 = radius * radius;
    out.offsets.resize(std::size_t(n) + 1);
    out.indices.clear();
    out.offsets[0] = 0;
    for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j < n; ++j)
            if (withinRadius(points[i], points[j], r2)) out.indices.push_back(j);
        out.offsets[i + 1] = Index(out.indices.size());
    }
}

}  // namespace tomato::spatial
