#pragma once
// KdTreeSearch: a kd-tree (nanoflann) neighbour search, the comparison the thesis left
// for future work (sec. 5.4). The tree is rebuilt on every build(); each particle is
// queried in the caller's order. Results are filtered with distance.h's test so the
// lists equal brute force exactly.
#include <memory>

#include "spatial/neighbour_lists.h"

namespace tomato::spatial {

class KdTreeSearch : public NeighbourSearch {
  public:
    KdTreeSearch();
    ~KdTreeSearch() override;
    void build(const Vec3Array& points, Real radius, NeighbourLists& out) override;
    const char* name() const override { return "nanoflann"; }
    std::size_t memoryBytes() const;  // the tree's pool and index array

  private:
    struct Tree;
    std::unique_ptr<Tree> tree_;
};

}  // namespace tomato::spatial
