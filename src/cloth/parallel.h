#pragma once
// OpenMP policy of the cloth loops: a parallel region costs microseconds (more on a busy
// machine), so loops over fewer items than this run on the calling thread. Results do
// not depend on it: every parallel loop writes disjoint items in a fixed order.
#include "core/types.h"

namespace tomato::cloth {

inline constexpr Index kParallelMinimum = 4096;

}  // namespace tomato::cloth
