#pragma once
// SortedCellList: the neighbour search of most modern SPH codes (e.g. the compact
// hashing of Ihmsen et al. 2011), a reference for the hierarchical hash. Each particle's
// cell key (eq. 5.2 hash of its cell of size r, table of 2n) is sorted with its index;
// a table gives each key's range of the sorted array; each particle, in the caller's
// order, scans the ranges of its 27 neighbour cells. Positions are not reordered: with
// shuffled input every candidate is a random memory access.
#include <cstdint>
#include <utility>
#include <vector>

#include "spatial/neighbour_lists.h"

namespace tomato::spatial {

class SortedCellList : public NeighbourSearch {
  public:
    void build(const Vec3Array& points, Real radius, NeighbourLists& out) override;
    const char* name() const override { return "cell_list"; }
    std::size_t memoryBytes() const;

  private:
    std::vector<std::pair<std::uint32_t, Index>> sorted_;  // (key, caller index)
    std::vector<Index> key_start_;                         // m + 1
    std::vector<std::uint32_t> visit_stamp_;
    std::uint32_t visit_ = 0;
};

}  // namespace tomato::spatial
