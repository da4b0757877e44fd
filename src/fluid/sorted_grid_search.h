#pragma once
// Fixed-radius neighbour search over a Z-ordered cell grid (thesis ch. 5's uniform
// subdivision, with cell size = radius): the fluid's fallback NeighbourSearch while
// spatial's structures are not linked in, and its source of a spatial ordering for
// particle reordering. Deterministic: each particle's list is gathered independently,
// in cell order, so one and two threads build identical lists.
#include <cstdint>
#include <vector>

#include "spatial/neighbour_lists.h"

namespace tomato::fluid {

class SortedGridSearch final : public spatial::NeighbourSearch {
public:
    void build(const Vec3Array& points, Real radius, spatial::NeighbourLists& out) override;
    const char* name() const override { return "sorted grid (fluid)"; }
    // Point indices in Z (Morton) order of their cells after the last build.
    const std::vector<Index>& order() const { return order_; }

private:
    struct Cell {
        std::uint64_t key;
        Index begin, end;
    };
    Index findCell(std::uint64_t key) const;

    std::vector<std::uint64_t> keys_;
    std::vector<std::pair<std::uint64_t, Index>> sorted_;
    std::vector<Index> order_;
    Vec3Array sorted_points_;
    std::vector<Cell> table_;
    std::uint64_t table_mask_ = 0;
    std::vector<Index> counts_;
};

}  // namespace tomato::fluid
