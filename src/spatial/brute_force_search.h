#pragma once
// BruteForceSearch: every pair tested, O(n^2). The reference the tests compare every
// other neighbour search against (same distance test, distance.h).
#include "spatial/neighbour_lists.h"

namespace tomato::spatial {

class BruteForceSearch : public NeighbourSearch {
  public:
    void build(const Vec3Array& points, Real radius, NeighbourLists& out) override;
    const char* name() const override { return "brute_force"; }
};

}  // namespace tomato::spatial
