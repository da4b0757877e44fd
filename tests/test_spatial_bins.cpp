// The dense grid's x bins (particle_cell_grid.h): a particle tests only the bins of each
// neighbour row that its half chord reaches. Lists must still equal brute force (as
// sets) wherever the bins are used: jittered lattices like the fig. 5.5 block, points
// exactly on bin borders at distance exactly r, large offsets, both the small-set path
// (lists in the caller's order) and the large one (cell order, then copied), one and
// two threads. And every distance kernel the processor runs (SSE2, AVX2, AVX-512, with
// their masked tails) equals the scalar test for every run length and position, up to
// the last element of the arrays.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/rng.h"
#include "neighbour_sets.h"
#include "spatial/brute_force_search.h"
#include "spatial/distance.h"
#include "spatial/hierarchical_hash.h"
#include "spatial/particle_cell_grid.h"
#include "spatial/radius_kernel.h"

using namespace tomato;
using namespace tomato::spatial;

namespace {

// Lists of the grid equal brute force; returns the grid's bins per cell.
int expectGridEqualsBruteForce(const Vec3Array& p, Real radius, const std::string& what) {
    BruteForceSearch brute;
    NeighbourLists want, got;
    brute.build(p, radius, want);
    ParticleCellGrid grid;
    grid.build(p, radius, got);
    EXPECT_EQ(got.offsets.back(), want.offsets.back()) << what;
    EXPECT_EQ(got.indices.size(), std::size_t(got.offsets.back())) << what;
    EXPECT_EQ(asSets(got), asSets(want)) << what;
    // A second build of the reused grid (buffers sized from the first) gives the same.
    NeighbourLists again;
    grid.build(p, radius, again);
    EXPECT_EQ(again.offsets, got.offsets) << what;
    EXPECT_EQ(again.indices, got.indices) << what;
    return grid.xBinsPerCell();
}

Vec3Array jitteredLattice(Rng& rng, int per_axis, Real spacing, Real jitter, const Vec3& origin) {
    Vec3Array p;
    for (int z = 0; z < per_axis; ++z)
        for (int y = 0; y < per_axis; ++y)
            for (int x = 0; x < per_axis; ++x)
                p.push_back(origin + spacing * Vec3(x, y, z) +
                            rng.uniformVec(Vec3::Constant(-jitter), Vec3::Constant(jitter)));
    std::shuffle(p.begin(), p.end(), rng.engine());
    return p;
}

}  // namespace

TEST(SpatialBins, JitteredBlockLikeTheClothSceneEqualsBruteForce) {
    // Fig. 5.5's block: 10^3 particles, spacing r / 2, jitter 10 %: 8 per cell, 8 bins.
    Rng rng(11);
    EXPECT_EQ(expectGridEqualsBruteForce(
                  jitteredLattice(rng, 10, 0.125, 0.0125, Vec3(-0.6, 1.0, -0.6)), 0.25, "block"),
              8);
    // Denser and sparser blocks: 2 and 4 bins per cell, and 1 (no bins) below 2 per cell.
    EXPECT_EQ(expectGridEqualsBruteForce(jitteredLattice(rng, 12, 0.2, 0.05, Vec3(0, 0, 0)), 0.3,
                                         "2 per cell"),
              2);
    EXPECT_EQ(expectGridEqualsBruteForce(jitteredLattice(rng, 13, 0.16, 0.04, Vec3(0, 0, 0)), 0.3,
                                         "4 per cell"),
              4);
    EXPECT_EQ(expectGridEqualsBruteForce(jitteredLattice(rng, 10, 0.3, 0.05, Vec3(0, 0, 0)), 0.3,
                                         "1 per cell"),
              1);
}

TEST(SpatialBins, PointsOnBinBordersAtDistanceExactlyR) {
    // Spacing r / 4 with r a power of two: every coordinate is exact and lies on a bin
    // border (bins of r / 8), and the lattice neighbours 4 steps away along an axis are
    // at distance exactly r (they are neighbours). 16^3 = 4096 points take the small-set
    // path, 21^3 = 9261 the large one.
    for (const int per_axis : {16, 21}) {
        Vec3Array p;
        for (int z = 0; z < per_axis; ++z)
            for (int y = 0; y < per_axis; ++y)
                for (int x = 0; x < per_axis; ++x)
                    p.push_back(Vec3(x, y, z) * (0.25 / 4) - Vec3(0.5, 0.25, 0));
        Rng rng(12);
        std::shuffle(p.begin(), p.end(), rng.engine());
        EXPECT_EQ(expectGridEqualsBruteForce(p, 0.25, "borders " + std::to_string(per_axis)), 8);
    }
}

TEST(SpatialBins, LargeOffsetsAndLargeSetsEqualBruteForce) {
    Rng rng(13);
    // At 1e6 the margin of the cell over r (it covers the rounding there) is what keeps
    // points at the window's edges.
    EXPECT_GT(expectGridEqualsBruteForce(jitteredLattice(rng, 12, 0.05, 0.02, Vec3(1e6, -1e6, 3e5)),
                                         0.1, "at 1e6"),
              1);
    // Random points, 9000 (the cell-order path with its copy pass), ~9 per cell.
    Vec3Array p;
    for (int i = 0; i < 9000; ++i) p.push_back(rng.uniformVec(Vec3(-1, -1, -1), Vec3(1, 1, 1)));
    EXPECT_EQ(expectGridEqualsBruteForce(p, 0.2, "random 9000"), 8);
}

TEST(SpatialBins, ListsAreTheSameSequenceWithOneAndTwoThreads) {
    Rng rng(14);
    const Vec3Array p = jitteredLattice(rng, 22, 0.06, 0.015, Vec3(0, 0, 0));  // 10648 points
    NeighbourLists one, two;
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    HierarchicalHash().build(p, 0.12, one);
    omp_set_num_threads(2);
    HierarchicalHash().build(p, 0.12, two);
    omp_set_num_threads(saved);
    EXPECT_EQ(one.offsets, two.offsets);
    EXPECT_EQ(one.indices, two.indices);
}

TEST(SpatialBins, KernelsEqualTheScalarTestForEveryRun) {
    Rng rng(15);
    const int n = 40;
    std::vector<Real> xs, ys, zs;
    std::vector<Index> ids;
    for (int i = 0; i < n; ++i) {
        const Vec3 q = rng.uniformVec(Vec3(-1, -1, -1), Vec3(1, 1, 1));
        xs.push_back(q.x());
        ys.push_back(q.y());
        zs.push_back(q.z());
        ids.push_back(100 + i);
    }
    const Real px = 0.1, py = -0.2, pz = 0.05, r2 = 0.8;
    xs[7] = px + std::sqrt(r2);  // exactly on the sphere (within rounding): as the scalar test says
    ys[7] = py;
    zs[7] = pz;
    for (const auto& [name, kernel] : radiusKernels())
        for (int begin = 0; begin <= n; ++begin)
            for (int end = begin; end <= n; ++end) {
                // Two runs: [begin, end) and the last (end - begin) % 5 elements of the arrays.
                const IndexRange runs[2] = {{begin, end}, {n - (end - begin) % 5, n}};
                std::vector<Index> want;
                for (const IndexRange& r : runs)
                    for (int j = r.begin; j < r.end; ++j)
                        if (squaredDistance(px, py, pz, xs[j], ys[j], zs[j]) <= r2)
                            want.push_back(ids[j]);
                std::vector<Index> got(2 * n + 8, -1);
                Index* const e = kernel(px, py, pz, r2, xs.data(), ys.data(), zs.data(), ids.data(),
                                        runs, 2, got.data());
                got.resize(std::size_t(e - got.data()));
                ASSERT_EQ(got, want) << name << ", run [" << begin << ", " << end << ")";
            }
}
