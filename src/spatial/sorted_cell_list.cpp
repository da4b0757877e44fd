#include "spatial/sorted_cell_list.h"

#include <algorithm>

#include "core/error.h"
#include "spatial/distance.h"
#include "spatial/prime.h"
#include "spatial/search_range.h"

namespace tomato::spatial {

void SortedCellList::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    if (!(radius > 0))
        throw InputError("sorted cell list: radius must be > 0, got " + std::to_string(radius));
    const Index n = Index(points.size());
    const Real inv = 1 / radius;
    const std::uint64_t m = nextPrime(2 * std::uint64_t(n) + 1);
    sorted_.resize(std::size_t(n));
    for (Index i = 0; i < n; ++i)
        sorted_[i] = {std::uint32_t(hashVoxel(voxelOf(points[i], inv), m)), i};
    std::sort(sorted_.begin(), sorted_.end());
    key_start_.assign(m + 1, 0);
    for (const auto& e : sorted_) ++key_start_[e.first + 1];
    for (std::uint64_t k = 0; k < m; ++k) key_start_[k + 1] += key_start_[k];
    if (visit_stamp_.size() != m) {
        visit_stamp_.assign(m, 0);
        visit_ = 0;
    }
    const Real r2 = radius * radius;
    const Real slack = searchSlack(radius, maxAbsCoordinate(points));
    out.offsets.resize(std::size_t(n) + 1);
    out.indices.clear();
    out.offsets[0] = 0;
    for (Index i = 0; i < n; ++i) {
        if (++visit_ == 0) {
            std::fill(visit_stamp_.begin(), visit_stamp_.end(), 0);
            visit_ = 1;
        }
        const Vec3& p = points[i];
        Voxel lo, hi;
        searchVoxels(p, slack, inv, lo, hi);
        for (VoxelIndex z = lo.z; z <= hi.z; ++z)
            for (VoxelIndex y = lo.y; y <= hi.y; ++y)
                for (VoxelIndex x = lo.x; x <= hi.x; ++x) {
                    const std::uint64_t k = hashVoxel({x, y, z}, m);
                    if (visit_stamp_[k] == visit_) continue;
                    visit_stamp_[k] = visit_;
                    for (Index s = key_start_[k]; s < key_start_[k + 1]; ++s) {
                        const Index j = sorted_[s].second;
                        if (withinRadius(p, points[j], r2)) out.indices.push_back(j);
                    }
                }
        out.offsets[i + 1] = Index(out.indices.size());
    }
}

std::size_t SortedCellList::memoryBytes() const {
    return sorted_.capacity() * sizeof(sorted_[0]) + key_start_.capacity() * sizeof(Index) +
           visit_stamp_.capacity() * sizeof(std::uint32_t);
}

}  // namespace tomato::spatial
