#pragma once
// The inner loop of the cell-based neighbour searches: append the ids of the points of
// a few contiguous runs [begin, end) that lie within r of p (positions as per-axis
// arrays). One call per particle for all its runs, so the broadcast of p and the call
// itself are paid once, not once per run. Branch-free: ids are written, the cursor
// advances only on hits. Three versions, chosen once at run time: SSE2 (two candidates
// per instruction, every x86-64), AVX2 (four, with a shuffle table to pack the hits and
// a masked load for the last 1-3 candidates of a run instead of a scalar loop) and
// AVX-512 (eight, the hits packed by a mask compress, masked loads and store at the end
// of a run).
// All compute exactly squaredDistance() of distance.h (no fused multiply-add), so
// results equal brute force.
// The caller leaves room for (sum of the runs' lengths) + 4 ids at dst.
#include <utility>
#include <vector>

#include "core/types.h"

namespace tomato::spatial {

struct IndexRange {
    Index begin, end;
};

using RadiusKernel = Index* (*)(Real px, Real py, Real pz, Real r2, const Real* xs, const Real* ys,
                                const Real* zs, const Index* ids, const IndexRange* runs,
                                int n_runs, Index* dst);

// The fastest kernel this processor runs.
RadiusKernel bestRadiusKernel();
// Every kernel this processor runs, slowest first, with its name (for tests).
std::vector<std::pair<const char*, RadiusKernel>> radiusKernels();
// The portable one (SSE2 on x86-64, plain C++ elsewhere).
Index* appendWithinRadius(Real px, Real py, Real pz, Real r2, const Real* xs, const Real* ys,
                          const Real* zs, const Index* ids, const IndexRange* runs, int n_runs,
                          Index* dst);

}  // namespace tomato::spatial
