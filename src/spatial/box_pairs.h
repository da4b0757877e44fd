#pragma once
// Box-against-box broad phase (thesis sec. 5.3.3.2: cloth-against-cloth contact needs
// element pairs, vertex–triangle and edge–edge, not only point paths): every pair of
// overlapping boxes, one from each of two sets or two of one set, through a uniform grid
// of cells sorted in cell order (deterministic: the pairs come out in cell order, the
// same for the same boxes). A pair is reported once, by the cell holding the lower
// corner of the two boxes' overlap.
#include <utility>
#include <vector>

#include "core/aabb.h"
#include "core/types.h"

namespace tomato::spatial {

// Pairs (i, j) with boxes first[i] and second[j] overlapping (closed boxes); with
// `second` null, pairs i < j of `first`. `cell` is the grid spacing (about the typical
// box size); boxes spanning many cells are compared with every box instead. The output
// holds each pair once, in cell order (not sorted by index).
void overlappingBoxPairs(const std::vector<AABB>& first, const std::vector<AABB>* second, Real cell,
                         std::vector<std::pair<Index, Index>>& out);

}  // namespace tomato::spatial
