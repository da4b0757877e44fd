// Neighbour lists of every NeighbourSearch equal brute force (as sets), on random,
// clustered, sheet-like, negative, very large and cell-border inputs (thesis ch. 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>

#include "core/rng.h"
#include "neighbour_sets.h"
#include "spatial/brute_force_search.h"
#include "spatial/cell_hash.h"
#include "spatial/hierarchical_hash.h"
#include "spatial/kd_tree_search.h"
#include "spatial/particle_cell_grid.h"
#include "spatial/sorted_cell_list.h"
#include "spatial/uniform_hash.h"

using namespace tomato;
using namespace tomato::spatial;

namespace {

std::vector<std::unique_ptr<NeighbourSearch>> allSearches() {
    std::vector<std::unique_ptr<NeighbourSearch>> v;
    v.push_back(std::make_unique<HierarchicalHash>());
    v.push_back(std::make_unique<UniformHash>());
    v.push_back(std::make_unique<UniformHash>(0.3));  // cells smaller than r: 5+ cells per axis
    v.push_back(std::make_unique<UniformHash>(4.0));  // cells much larger than r
    v.push_back(std::make_unique<SortedCellList>());
    v.push_back(std::make_unique<KdTreeSearch>());
    return v;
}

void expectAllEqualBruteForce(const Vec3Array& points, Real radius, const std::string& what) {
    BruteForceSearch brute;
    NeighbourLists expected;
    brute.build(points, radius, expected);
    const auto want = asSets(expected);
    std::size_t total = 0;
    for (const auto& s : want) total += s.size();
    for (auto& search : allSearches()) {
        NeighbourLists got;
        search->build(points, radius, got);
        ASSERT_EQ(got.count(), Index(points.size())) << search->name() << " on " << what;
        ASSERT_EQ(got.offsets.back(), Index(total)) << search->name() << " on " << what;
        const auto have = asSets(got);
        for (std::size_t i = 0; i < want.size(); ++i)
            ASSERT_EQ(have[i], want[i]) << search->name() << " on " << what << ", particle " << i;
    }
    // Self is always included.
    for (std::size_t i = 0; i < want.size(); ++i)
        EXPECT_TRUE(std::binary_search(want[i].begin(), want[i].end(), Index(i)));
}

Vec3Array randomBox(Rng& rng, int n, const Vec3& lo, const Vec3& hi) {
    Vec3Array p;
    for (int i = 0; i < n; ++i) p.push_back(rng.uniformVec(lo, hi));
    return p;
}

}  // namespace

TEST(SpatialHashFunction, FloorIsCorrectForNegativeCoordinates) {
    EXPECT_EQ(voxelCoordinate(-0.5, 1.0), -1);
    EXPECT_EQ(voxelCoordinate(-1.0, 1.0), -1);
    EXPECT_EQ(voxelCoordinate(-1.0000001, 1.0), -2);
    EXPECT_EQ(voxelCoordinate(0.0, 1.0), 0);
    EXPECT_EQ(voxelCoordinate(0.999, 1.0), 0);
    EXPECT_EQ(voxelCoordinate(-0.3, 4.0), -2);  // cell 0.25
    // Parent voxels nest (definition 5.1): floor division by 2^k, negatives included.
    EXPECT_EQ(parentVoxel({-1, -2, -3}, 1), (Voxel{-1, -1, -2}));
    EXPECT_EQ(parentVoxel({5, 4, -8}, 2), (Voxel{1, 1, -2}));
    // Voxels -1 and 0 hash differently (a truncating cast would merge them).
    EXPECT_NE(hashVoxel({-1, 0, 0}, 1000003), hashVoxel({0, 0, 0}, 1000003));
    EXPECT_THROW(voxelCoordinate(std::nan(""), 1.0), InputError);
}

TEST(SpatialNeighbours, RandomUniform) {
    Rng rng(1);
    expectAllEqualBruteForce(randomBox(rng, 1500, Vec3(0, 0, 0), Vec3(1, 1, 1)), 0.09, "random");
}

TEST(SpatialNeighbours, Clustered) {
    Rng rng(2);
    Vec3Array p;
    std::normal_distribution<Real> g(0, 0.02);
    for (int c = 0; c < 6; ++c) {
        const Vec3 centre = rng.uniformVec(Vec3(-1, -1, -1), Vec3(1, 1, 1));
        for (int i = 0; i < 250; ++i)
            p.push_back(centre + Vec3(g(rng.engine()), g(rng.engine()), g(rng.engine())));
    }
    expectAllEqualBruteForce(p, 0.03, "clustered");
}

TEST(SpatialNeighbours, SheetLikeAndDiagonalSheet) {
    Rng rng(3);
    Vec3Array flat, diagonal;
    for (int i = 0; i < 1200; ++i) {
        const Real u = rng.uniform(), v = rng.uniform();
        flat.push_back(Vec3(u, 0.5 + rng.uniform(-1e-3, 1e-3), v));
        diagonal.push_back(Vec3(u, v, u + v));  // sparse in its bounding box: hashed cells
    }
    expectAllEqualBruteForce(flat, 0.05, "sheet");
    expectAllEqualBruteForce(diagonal, 0.02, "diagonal sheet");
}

TEST(SpatialNeighbours, NegativeAndVeryLargeCoordinates) {
    Rng rng(4);
    expectAllEqualBruteForce(randomBox(rng, 800, Vec3(-10, -20, -30), Vec3(-9, -19, -29)), 0.12,
                             "negative");
    // Two clusters 2e6 apart: far too sparse for a dense grid, cells are hashed.
    Vec3Array far = randomBox(rng, 500, Vec3::Constant(1e6), Vec3::Constant(1e6 + 1));
    for (const Vec3& q : randomBox(rng, 500, Vec3::Constant(-1e6 - 1), Vec3::Constant(-1e6)))
        far.push_back(q);
    expectAllEqualBruteForce(far, 0.15, "+-1e6");
    ParticleCellGrid grid;
    grid.sort(far, 0.15);
    EXPECT_FALSE(grid.dense());
    // One cluster at 1e6: dense grid at large offsets.
    expectAllEqualBruteForce(
        randomBox(rng, 800, Vec3(1e6, -1e6, 1e6), Vec3(1e6 + 1, -1e6 + 1, 1e6 + 1)), 0.12,
        "at 1e6");
}

TEST(SpatialNeighbours, PointsExactlyOnCellBordersAndAtDistanceR) {
    // A lattice of spacing exactly r = 0.25 (a power of two: every coordinate is exact,
    // lies on a cell border, and lattice neighbours are at distance exactly r).
    Vec3Array p;
    for (int z = -4; z < 4; ++z)
        for (int y = -4; y < 4; ++y)
            for (int x = -4; x < 4; ++x) p.push_back(Vec3(x, y, z) * 0.25);
    expectAllEqualBruteForce(p, 0.25, "lattice r");
    BruteForceSearch brute;
    NeighbourLists l;
    brute.build(p, 0.25, l);
    const Index interior = 4 * 64 + 4 * 8 + 4;  // (0, 0, 0): itself and 6 face neighbours
    EXPECT_EQ(l.end(interior) - l.begin(interior), 7);
    // The same lattice, shuffled, at a radius that is not a power of two.
    Rng rng(5);
    std::shuffle(p.begin(), p.end(), rng.engine());
    expectAllEqualBruteForce(p, 0.3, "shuffled lattice");
}

TEST(SpatialNeighbours, EmptyAndSinglePoint) {
    expectAllEqualBruteForce({}, 0.1, "empty");
    expectAllEqualBruteForce({Vec3(3, -2, 1)}, 0.1, "single");
    HierarchicalHash h;
    NeighbourLists l;
    EXPECT_THROW(h.build({Vec3::Zero()}, 0.0, l), InputError);
    EXPECT_THROW(h.build({Vec3(0, std::nan(""), 0)}, 0.1, l), InputError);
}

TEST(SpatialNeighbours, OrderIsAPermutationInCellOrder) {
    Rng rng(6);
    const Vec3Array p = randomBox(rng, 3000, Vec3(0, 0, 0), Vec3(2, 2, 2));
    HierarchicalHash h;
    NeighbourLists l;
    h.build(p, 0.1, l);
    std::vector<Index> order = h.order();
    ASSERT_EQ(order.size(), p.size());
    // Permuted points (new[q] = old[order[q]]) give the same lists, renamed.
    Vec3Array permuted(p.size());
    for (std::size_t q = 0; q < p.size(); ++q) permuted[q] = p[order[q]];
    NeighbourLists lp;
    h.build(permuted, 0.1, lp);
    for (std::size_t q = 0; q < p.size(); ++q) {
        std::vector<Index> renamed;
        for (Index k = lp.begin(Index(q)); k < lp.end(Index(q)); ++k)
            renamed.push_back(order[lp.indices[k]]);
        std::sort(renamed.begin(), renamed.end());
        std::vector<Index> direct(l.indices.begin() + l.begin(order[q]),
                                  l.indices.begin() + l.end(order[q]));
        std::sort(direct.begin(), direct.end());
        ASSERT_EQ(renamed, direct);
    }
    std::sort(order.begin(), order.end());
    for (std::size_t i = 0; i < order.size(); ++i) ASSERT_EQ(order[i], Index(i));
}

TEST(SpatialPointQueries, ParticlesNearBoxMatchBruteForce) {
    Rng rng(7);
    for (const bool sparse : {false, true}) {
        Vec3Array p = randomBox(rng, 2000, Vec3(-1, -1, -1), Vec3(1, 1, 1));
        if (sparse)
            for (Vec3& q : p) q.x() += (q.y() > 0 ? 5e5 : -5e5);
        HierarchicalHash h;
        NeighbourLists l;
        h.build(p, 0.1, l);
        for (int k = 0; k < 50; ++k) {
            const Vec3 c = p[std::size_t(k * 37)];
            AABB box;
            box.expand(c - Vec3(0.03, 0.05, 0.02));
            box.expand(c + Vec3(0.04, 0.01, 0.06));
            for (const Real radius : {0.05, 0.1, 0.23}) {
                std::vector<Index> got;
                h.particlesNearBox(box, radius, got);
                std::sort(got.begin(), got.end());
                std::vector<Index> want;
                for (Index i = 0; i < Index(p.size()); ++i) {
                    Real d2 = 0;
                    for (int a = 0; a < 3; ++a) {
                        const Real d =
                            std::max({box.min[a] - p[i][a], p[i][a] - box.max[a], Real(0)});
                        d2 += d * d;
                    }
                    if (d2 <= radius * radius) want.push_back(i);
                }
                ASSERT_EQ(got, want)
                    << "sparse=" << sparse << " query " << k << " radius " << radius;
            }
        }
    }
}

TEST(SpatialNeighbours, UniformHashAtThesisCellSizes) {
    Rng rng(8);
    const Vec3Array p = randomBox(rng, 800, Vec3(-2, -2, -2), Vec3(2, 2, 2));
    BruteForceSearch brute;
    NeighbourLists expected;
    brute.build(p, 0.4, expected);
    for (int e = -3; e <= 3; ++e) {
        UniformHash u(std::ldexp(1.0, e));
        NeighbourLists got;
        u.build(p, 0.4, got);
        EXPECT_EQ(asSets(got), asSets(expected)) << "cell 2^" << e;
    }
}
