#include "spatial/box_pairs.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace tomato::spatial {

namespace {

using Cell = std::array<std::int64_t, 3>;

// One key per cell, 21 bits per coordinate (cells of the same key are the same cell as
// long as the boxes span fewer than 2^21 cells per axis: far more than any scene).
std::uint64_t keyOf(const Cell& c) {
    constexpr std::uint64_t mask = (std::uint64_t(1) << 21) - 1;
    return ((std::uint64_t(c[0]) & mask) << 42) | ((std::uint64_t(c[1]) & mask) << 21) |
           (std::uint64_t(c[2]) & mask);
}

struct Entry {
    std::uint64_t cell;
    Index item;  // >= 0: of `first`; < 0: -1 - index of `second`
    bool operator<(const Entry& o) const { return cell != o.cell ? cell < o.cell : item < o.item; }
};

Cell cellOf(const Vec3& p, Real inverse) {
    return {std::int64_t(std::floor(p.x() * inverse)), std::int64_t(std::floor(p.y() * inverse)),
            std::int64_t(std::floor(p.z() * inverse))};
}

// Boxes spanning more cells than this go to the brute-force list.
constexpr std::int64_t kMaxCells = 64;

}  // namespace

void overlappingBoxPairs(const std::vector<AABB>& first, const std::vector<AABB>* second, Real cell,
                         std::vector<std::pair<Index, Index>>& out) {
    out.clear();
    const Real inverse = 1 / cell;
    std::vector<Entry> entries;
    std::vector<Index> large;  // encoded like Entry::item
    auto box = [&](Index item) -> const AABB& {
        return item >= 0 ? first[std::size_t(item)] : (*second)[std::size_t(-1 - item)];
    };
    auto add = [&](const std::vector<AABB>& boxes, bool is_second) {
        for (std::size_t k = 0; k < boxes.size(); ++k) {
            const AABB& b = boxes[k];
            if (b.empty()) continue;
            const Index item = is_second ? -1 - Index(k) : Index(k);
            const Cell lo = cellOf(b.min, inverse), hi = cellOf(b.max, inverse);
            const std::int64_t n = (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1);
            if (n > kMaxCells || n <= 0) {
                large.push_back(item);
                continue;
            }
            for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
                for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
                    for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
                        entries.push_back({keyOf({x, y, z}), item});
        }
    };
    add(first, false);
    if (second) add(*second, true);
    std::sort(entries.begin(), entries.end());

    auto emit = [&](Index a, Index b) {
        // Orient the pair as (first index, second index), or (smaller, larger) in one set.
        if (second) {
            if ((a >= 0) == (b >= 0)) return;
            if (a < 0) std::swap(a, b);
            out.push_back({a, -1 - b});
        } else {
            out.push_back({std::min(a, b), std::max(a, b)});
        }
    };
    for (std::size_t begin = 0; begin < entries.size();) {
        std::size_t end = begin + 1;
        while (end < entries.size() && entries[end].cell == entries[begin].cell) ++end;
        const std::uint64_t c = entries[begin].cell;
        for (std::size_t i = begin; i < end; ++i)
            for (std::size_t j = i + 1; j < end; ++j) {
                const AABB &a = box(entries[i].item), &b = box(entries[j].item);
                if (!a.overlaps(b)) continue;
                // Only the cell of the overlap's lower corner reports the pair.
                if (keyOf(cellOf(a.min.cwiseMax(b.min), inverse)) != c) continue;
                emit(entries[i].item, entries[j].item);
            }
        begin = end;
    }
    // Large boxes against everything (each pair once: a large box against a smaller one,
    // or against a large one of higher encoding).
    std::sort(large.begin(), large.end());
    for (std::size_t k = 0; k < large.size(); ++k) {
        const Index a = large[k];
        for (std::size_t j = k + 1; j < large.size(); ++j)
            if (box(a).overlaps(box(large[j]))) emit(a, large[j]);
        auto scan = [&](const std::vector<AABB>& boxes, bool is_second) {
            for (std::size_t m = 0; m < boxes.size(); ++m) {
                const Index b = is_second ? -1 - Index(m) : Index(m);
                if (std::binary_search(large.begin(), large.end(), b)) continue;
                if (!boxes[m].empty() && box(a).overlaps(boxes[m])) emit(a, b);
            }
        };
        scan(first, false);
        if (second) scan(*second, true);
    }
}

}  // namespace tomato::spatial
