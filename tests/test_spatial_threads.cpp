// OpenMP in the spatial structures (results with one thread and two threads equal,
// docs/architecture.md): neighbour lists equal as sequences, candidate pairs equal in
// order, for the dense and the hashed particle grids; the parallel neighbour build (over
// 8192 points) equals brute force; the division-free modulus of eqs. 5.2-5.3 equals the %
// operator.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <random>

#include "core/rng.h"
#include "spatial/brute_force_search.h"
#include "spatial/hierarchical_hash.h"
#include "spatial/prime.h"

using namespace tomato;
using namespace tomato::spatial;

namespace {

// Restores the thread count when a test ends, whatever it asserted.
struct ThreadCount {
    int saved = omp_get_max_threads();
    ~ThreadCount() { omp_set_num_threads(saved); }
};

Vec3Array randomBox(Rng& rng, int n, const Vec3& lo, const Vec3& hi) {
    Vec3Array p;
    for (int i = 0; i < n; ++i) p.push_back(rng.uniformVec(lo, hi));
    return p;
}

// Over 8192 points (the parallel build); `far` adds a second cluster 2e6 away,
// so the cells are hashed instead of dense.
Vec3Array bigInput(bool far) {
    Rng rng(77);
    Vec3Array p = randomBox(rng, 12000, Vec3(0, 0, 0), Vec3(1, 1, 1));
    if (far)
        for (int i = 0; i < 3000; ++i) p[i] += Vec3(2e6, -1e6, 5e5);
    return p;
}

NeighbourLists buildWith(int threads, const Vec3Array& p, Real r) {
    omp_set_num_threads(threads);
    HierarchicalHash h;
    NeighbourLists l;
    h.build(p, r, l);
    h.build(p, r, l);  // reused structure, as in a simulation
    return l;
}

}  // namespace

TEST(SpatialThreads, PrimeModulusEqualsTheRemainder) {
    std::mt19937_64 g(5);
    const std::uint64_t primes[] = {
        2, 3, 61, 1061, 3049, 2000003, 4294967291ULL, nextPrime(std::uint64_t(1) << 40)};
    for (const std::uint64_t m : primes) {
        const PrimeModulus mod(m);
        const std::uint64_t all = ~std::uint64_t(0);
        const std::uint64_t edges[] = {
            0, 1, m - 1, m, m + 1, all, all - 1, (all / m) * m, (all / m) * m - 1};
        for (const std::uint64_t a : edges) ASSERT_EQ(mod.reduce(a), a % m) << a << " mod " << m;
        for (int k = 0; k < 20000; ++k) {
            const std::uint64_t a = g();
            ASSERT_EQ(mod.reduce(a), a % m) << a << " mod " << m;
            const std::uint64_t x = a % m, y = g() % m;
            ASSERT_EQ(mod.add(x, y), (x + y) % m);
        }
    }
}

TEST(SpatialThreads, ParallelNeighbourListsEqualBruteForce) {
    for (bool far : {false, true}) {
        const Vec3Array p = bigInput(far);
        const Real r = 0.06;
        BruteForceSearch brute;
        NeighbourLists want, got;
        brute.build(p, r, want);
        HierarchicalHash h;
        h.build(p, r, got);
        ASSERT_EQ(got.offsets, want.offsets) << (far ? "hashed" : "dense");
        for (Index i = 0; i < got.count(); ++i) {
            std::vector<Index> a(got.indices.begin() + got.begin(i),
                                 got.indices.begin() + got.end(i));
            std::vector<Index> b(want.indices.begin() + want.begin(i),
                                 want.indices.begin() + want.end(i));
            std::sort(a.begin(), a.end());
            std::sort(b.begin(), b.end());
            ASSERT_EQ(a, b) << (far ? "hashed" : "dense") << ", particle " << i;
        }
    }
}

TEST(SpatialThreads, NeighbourListsAreTheSameSequenceWithOneAndTwoThreads) {
    ThreadCount restore;
    for (bool far : {false, true}) {
        const Vec3Array p = bigInput(far);
        const NeighbourLists one = buildWith(1, p, 0.05), two = buildWith(2, p, 0.05);
        EXPECT_EQ(one.offsets, two.offsets) << (far ? "hashed" : "dense");
        EXPECT_EQ(one.indices, two.indices) << (far ? "hashed" : "dense");
        EXPECT_GT(one.indices.size(), p.size() * 3);
    }
}

TEST(SpatialThreads, CandidatePairsAreTheSameSequenceWithOneAndTwoThreads) {
    ThreadCount restore;
    // A waving sheet of 2x70x70 triangles (5041 vertices) and 5000 particles falling through it,
    // some fast; enough points for the parallel path (>= 4096).
    const int n = 70;
    Vec3Array x0, x1;
    std::vector<TriangleIndices> tris;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            x0.push_back(Vec3(i * 0.03, 0.02 * std::sin(i * 0.3), j * 0.03));
            x1.push_back(x0.back() + Vec3(0, 0.01 * std::cos(j * 0.2), 0));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = j * (n + 1) + i;
            tris.push_back({a, a + 1, a + n + 1});
            tris.push_back({a + 1, a + n + 2, a + n + 1});
        }
    Rng rng(8);
    Vec3Array p0, p1;
    for (int k = 0; k < 5000; ++k) {
        p0.push_back(rng.uniformVec(Vec3(0, -0.1, 0), Vec3(2, 0.1, 2)));
        p1.push_back(p0.back() + (k % 7 == 0 ? 0.3 : 0.02) *
                                     rng.uniformVec(Vec3::Constant(-1), Vec3::Constant(1)));
    }
    std::vector<CandidatePair> filtered1, filtered2, *filtered = &filtered1;
    auto run = [&](int threads, std::vector<CandidatePair>& particles,
                   std::vector<CandidatePair>& vertices, std::vector<Index>& in_cell) {
        omp_set_num_threads(threads);
        HierarchicalHash h({.particle_radius = 0.02});
        for (int step = 0; step < 2; ++step) {  // the second step reuses the structure
            h.beginStep();
            const Index first = h.triangles().add(x0, x1, tris, h.epsilon());
            h.insertTriangles();
            particles.clear();
            vertices.clear();
            filtered->clear();
            h.collectParticleCandidates(p0, p1, particles);
            h.collectVertexCandidates(x0, x1, vertices);
            h.collectVertexCandidates(x0, x1, tris, first, *filtered);  // own triangles filtered
        }
        in_cell.clear();
        for (int k = 0; k < 50; ++k)
            h.forEachParticleInCell(p1[k], [&](Index i) { in_cell.push_back(i); });
    };
    std::vector<CandidatePair> p1t, v1t, p2t, v2t;
    std::vector<Index> c1, c2;
    run(1, p1t, v1t, c1);
    filtered = &filtered2;
    run(2, p2t, v2t, c2);
    EXPECT_GT(filtered1.size(), 100u);
    EXPECT_LT(filtered1.size(), v1t.size());  // the own triangles are gone
    EXPECT_EQ(filtered1, filtered2);
    EXPECT_GT(p1t.size(), 1000u);
    EXPECT_GT(v1t.size(), 1000u);
    EXPECT_EQ(p1t, p2t);
    EXPECT_EQ(v1t, v2t);
    EXPECT_EQ(c1, c2);  // particle lists of the cells, in the same order
    auto sorted = [](std::vector<CandidatePair> v) {
        std::sort(v.begin(), v.end(), [](const CandidatePair& a, const CandidatePair& b) {
            return a.point != b.point ? a.point < b.point : a.triangle < b.triangle;
        });
        return v;
    };
    EXPECT_EQ(sorted(p1t), sorted(p2t));
}
