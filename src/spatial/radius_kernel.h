#pragma once
// The inner loop of the cell-based neighbour searches: append the ids of the points of
// one contiguous run [begin, end) that lie within r of p (positions as per-axis arrays).
// Branch-free: ids are written, the cursor advances only on hits. Two versions, chosen
// once at run time: SSE2 (two candidates per instruction, every x86-64) and AVX2 (four,
// with a shuffle table to pack the hits). Both compute exactly squaredDistance() of
// distance.h (no fused multiply-add), so results equal brute force.
// The caller leaves room for (end - begin) + 4 ids at dst.
#include "core/types.h"

namespace tomato::spatial {

using RadiusKernel = Index* (*)(Real px, Real py, Real pz, Real r2, const Real* xs, const Real* ys, const Real* zs,
                                const Index* ids, Index begin, Index end, Index* dst);

// The fastest kernel this processor runs.
RadiusKernel bestRadiusKernel();
// The portable one (SSE2 on x86-64, plain C++ elsewhere).
Index* appendWithinRadius(Real px, Real py, Real pz, Real r2, const Real* xs, const Real* ys, const Real* zs,
                          const Index* ids, Index begin, Index end, Index* dst);

}  // namespace tomato::spatial
