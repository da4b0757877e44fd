#pragma once
// Test helper: neighbour lists as sorted sets, so lists from different structures (or in
// a different order within a list) compare equal when they hold the same neighbours.
#include <algorithm>
#include <vector>

#include "spatial/neighbour_lists.h"

namespace tomato::spatial {

inline std::vector<std::vector<Index>> asSets(const NeighbourLists& l) {
    std::vector<std::vector<Index>> s(std::size_t(l.count()));
    for (Index i = 0; i < l.count(); ++i) {
        s[i].assign(l.indices.begin() + l.begin(i), l.indices.begin() + l.end(i));
        std::sort(s[i].begin(), s[i].end());
    }
    return s;
}

}  // namespace tomato::spatial
