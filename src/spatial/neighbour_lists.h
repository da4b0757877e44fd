#pragma once
// Fixed-radius neighbour lists in compressed-row form (thesis ch. 5; one structure
// answers every neighbour query, docs/architecture.md). Particle i's neighbours are
// indices[offsets[i] .. offsets[i+1]), the particle itself included, in no particular
// order. Contiguous arrays, so SPH loops stream through them without pointer chasing.
#include <vector>

#include "core/types.h"

namespace tomato::spatial {

struct NeighbourLists {
    std::vector<Index> offsets;  // size n + 1
    std::vector<Index> indices;  // size offsets[n]
    Index count() const { return offsets.empty() ? 0 : Index(offsets.size() - 1); }
    Index begin(Index i) const { return offsets[i]; }
    Index end(Index i) const { return offsets[i + 1]; }
};

// Any structure that builds full neighbour lists of a point set for a radius: the
// hierarchical hash, the uniform hash, the sorted cell list, nanoflann, brute force.
// Implementations keep their buffers between calls (no allocation after warm-up).
class NeighbourSearch {
  public:
    virtual ~NeighbourSearch() = default;
    // Neighbours j of each i with |x_i - x_j| <= radius (self included).
    virtual void build(const Vec3Array& points, Real radius, NeighbourLists& out) = 0;
    virtual const char* name() const = 0;
};

}  // namespace tomato::spatial
