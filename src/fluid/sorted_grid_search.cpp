#include "fluid/sorted_grid_search.h"

#include <algorithm>
#include <cmath>

namespace tomato::fluid {
namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
constexpr std::int64_t kBias = std::int64_t(1) << 20;  // 21 bits per axis

std::uint64_t spreadBits(std::uint64_t v) {  // 21 bits -> every third of 63
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

std::int64_t cellCoord(Real x, Real inv) {
    const std::int64_t c = std::int64_t(std::floor(x * inv)) + kBias;
    return std::clamp<std::int64_t>(c, 1, 2 * kBias - 2);
}

std::uint64_t morton(std::int64_t x, std::int64_t y, std::int64_t z) {
    return spreadBits(std::uint64_t(x)) | spreadBits(std::uint64_t(y)) << 1 |
           spreadBits(std::uint64_t(z)) << 2;
}

std::uint64_t slotOf(std::uint64_t key, std::uint64_t mask) {
    return (key * 0x9E3779B97F4A7C15ULL >> 17) & mask;
}

}  // namespace

Index SortedGridSearch::findCell(std::uint64_t key) const {
    for (std::uint64_t s = slotOf(key, table_mask_);; s = (s + 1) & table_mask_) {
        if (table_[s].key == key) return Index(s);
        if (table_[s].key == kEmpty) return -1;
    }
}

void SortedGridSearch::build(const Vec3Array& points, Real radius, spatial::NeighbourLists& out) {
    const Index n = Index(points.size());
    const Real inv = 1 / radius;
    const Real r2 = radius * radius;
    sorted_.resize(n);
    keys_.resize(n);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Vec3& p = points[i];
        keys_[i] = morton(cellCoord(p.x(), inv), cellCoord(p.y(), inv), cellCoord(p.z(), inv));
        sorted_[i] = {keys_[i], i};
    }
    std::sort(sorted_.begin(), sorted_.end());
    order_.resize(n);
    sorted_points_.resize(n);
    for (Index k = 0; k < n; ++k) {
        order_[k] = sorted_[k].second;
        sorted_points_[k] = points[order_[k]];
    }
    // Open-addressing table: cell key -> its run in the sorted array.
    std::uint64_t cap = 16;
    while (cap < 2 * std::uint64_t(n) + 16) cap <<= 1;
    table_.assign(cap, Cell{kEmpty, 0, 0});
    table_mask_ = cap - 1;
    for (Index k = 0; k < n;) {
        Index e = k + 1;
        while (e < n && sorted_[e].first == sorted_[k].first) ++e;
        std::uint64_t s = slotOf(sorted_[k].first, table_mask_);
        while (table_[s].key != kEmpty) s = (s + 1) & table_mask_;
        table_[s] = Cell{sorted_[k].first, k, e};
        k = e;
    }

    // Two gathers (count, then fill) keep each list independent of thread scheduling.
    auto visit = [&](Index i, auto&& emit) {
        const Vec3& p = points[i];
        const std::int64_t cx = cellCoord(p.x(), inv), cy = cellCoord(p.y(), inv),
                           cz = cellCoord(p.z(), inv);
        for (std::int64_t dz = -1; dz <= 1; ++dz)
            for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                    const Index c = findCell(morton(cx + dx, cy + dy, cz + dz));
                    if (c < 0) continue;
                    for (Index k = table_[c].begin; k < table_[c].end; ++k)
                        if ((sorted_points_[k] - p).squaredNorm() <= r2) emit(order_[k]);
                }
    };
    counts_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
    for (Index i = 0; i < n; ++i) {
        Index c = 0;
        visit(i, [&](Index) { ++c; });
        counts_[i] = c;
    }
    out.offsets.resize(n + 1);
    out.offsets[0] = 0;
    for (Index i = 0; i < n; ++i) out.offsets[i + 1] = out.offsets[i] + counts_[i];
    out.indices.resize(out.offsets[n]);
#pragma omp parallel for schedule(dynamic, 256)
    for (Index i = 0; i < n; ++i) {
        Index w = out.offsets[i];
        visit(i, [&](Index j) { out.indices[w++] = j; });
    }
}

}  // namespace tomato::fluid
