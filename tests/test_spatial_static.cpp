// Static obstacles (addStaticTriangles): kept in their cells across steps, they must give
// exactly the pairs of the same triangles re-inserted every step, also when the tables
// grow, a class is added at run time, or the static set is replaced.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "spatial/hierarchical_hash.h"
#include "spatial/uniform_hash.h"

using namespace tomato;
using namespace tomato::spatial;

namespace {
struct Grid {
    Vec3Array x;
    std::vector<TriangleIndices> triangles;
};

Grid grid(int n, Real size, const Vec3& corner) {
    Grid g;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) g.x.push_back(corner + Vec3(i * size / n, 0, j * size / n));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = j * (n + 1) + i;
            g.triangles.push_back({a, a + 1, a + n + 1});
            g.triangles.push_back({a + 1, a + n + 2, a + n + 1});
        }
    return g;
}

// A static floor (two plates of different sizes, so several classes), a waving cloth,
// particles falling through both; more particles from step 4 (the tables grow), one
// huge moving triangle from step 6 (the hierarchical hash adds a class), the floor
// replaced by a lifted copy at step 8.
template <class Hash>
std::vector<std::vector<CandidatePair>> run(Hash& hash, bool use_static) {
    Grid floor = grid(8, 2.0, Vec3(0, 0.1, 0));
    const Grid big = grid(4, 4.0, Vec3(-1, -0.2, -1));
    for (const Vec3& p : big.x) floor.x.push_back(p);
    const Index base = Index(grid(8, 2.0, Vec3(0, 0.1, 0)).x.size());
    for (const TriangleIndices& t : big.triangles)
        floor.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    Grid cloth = grid(10, 2.0, Vec3(0, 0.5, 0));
    const Grid huge = grid(1, 40.0, Vec3(-20, 0.3, -20));
    Rng rng(7);
    Vec3Array p0, p1;
    for (int k = 0; k < 400; ++k) p0.push_back(rng.uniformVec(Vec3(0, 0.0, 0), Vec3(2, 0.8, 2)));
    std::vector<std::vector<CandidatePair>> steps;
    Vec3Array c0 = cloth.x, c1 = cloth.x;
    for (int k = 0; k < 10; ++k) {
        if (k == 4)
            for (int i = 0; i < 3000; ++i)
                p0.push_back(rng.uniformVec(Vec3(0, 0.0, 0), Vec3(2, 0.8, 2)));
        if (k == 8) {
            for (Vec3& x : floor.x) x.y() += 0.25;
            if (use_static) hash.clearStaticTriangles();
        }
        p1 = p0;
        for (Vec3& p : p1) p.y() -= 0.05;
        c0 = c1;
        for (Vec3& x : c1) x.y() = 0.5 + 0.1 * std::sin(0.5 * k + 2 * x.x());
        hash.beginStep();
        if (use_static) {
            if (k == 0 || k == 8) {
                EXPECT_EQ(hash.addStaticTriangles(floor.x, floor.triangles), 0);
            }
        } else {
            EXPECT_EQ(hash.triangles().add(floor.x, floor.x, floor.triangles, hash.epsilon()), 0);
        }
        const Index first = hash.triangles().add(c0, c1, cloth.triangles, hash.epsilon());
        EXPECT_EQ(first, Index(floor.triangles.size()));
        if (k >= 6) hash.triangles().add(huge.x, huge.x, huge.triangles, hash.epsilon());
        hash.insertTriangles();
        std::vector<CandidatePair> pairs;
        hash.collectParticleCandidates(p0, p1, pairs);
        hash.collectVertexCandidates(c0, c1, cloth.triangles, first, pairs);
        steps.push_back(pairs);
        p0 = p1;
    }
    return steps;
}

std::size_t floorPairs(const std::vector<std::vector<CandidatePair>>& steps,
                       Index floor_triangles) {
    std::size_t n = 0;
    for (const auto& s : steps)
        for (const CandidatePair& c : s) n += c.triangle < floor_triangles;
    return n;
}

// Runs `run` with the static obstacle and re-inserted; the pairs must be the same
// sequence at every step. Returns the static run's pairs.
template <class Hash>
std::vector<std::vector<CandidatePair>> expectSameAsReinserted(Hash& with_static_hash,
                                                               Hash& reinserted_hash) {
    const auto with_static = run(with_static_hash, true);
    const auto reinserted = run(reinserted_hash, false);
    EXPECT_EQ(with_static.size(), reinserted.size());
    for (std::size_t k = 0; k < std::min(with_static.size(), reinserted.size()); ++k)
        EXPECT_EQ(with_static[k], reinserted[k]) << "step " << k;
    return with_static;
}
}  // namespace

TEST(SpatialStatic, HierarchicalStaticObstacleGivesTheReinsertedPairs) {
    HierarchicalHash a({.particle_radius = 0.125}), b({.particle_radius = 0.125});
    const auto with_static = expectSameAsReinserted(a, b);
    EXPECT_GT(floorPairs(with_static, 2 * 64 + 2 * 16), 0u);  // particles do cross the floor
    EXPECT_EQ(a.classesAddedAtRunTime(), 1);
    EXPECT_EQ(a.classExponents(), b.classExponents());
}

TEST(SpatialStatic, HierarchicalStaticTrianglesInTheParticleClassSurviveItsGrowth) {
    // r = 0.3: C^p = 2^-1 holds the floor's small plate and the cloth. At step 0 and when
    // 3000 particles arrive at step 4, C^p is resized in the middle of the step (its own
    // modulus), and its static and moving triangles are re-keyed into the new table.
    HierarchicalHash a({.particle_radius = 0.3}), b({.particle_radius = 0.3});
    const auto with_static = expectSameAsReinserted(a, b);
    EXPECT_EQ(a.particleClassExponent(), -1);
    EXPECT_GT(floorPairs(with_static, 2 * 64), 0u);  // pairs with the small plate, a C^p triangle
    // The particle table was sized for the 3400 particles and its triangles, at least.
    EXPECT_GE(a.tableSizes().back(), 3400u);
}

TEST(SpatialStatic, UniformStaticObstacleGivesTheReinsertedPairs) {
    UniformHash a(0.25), b(0.25);
    const auto with_static = expectSameAsReinserted(a, b);
    EXPECT_GT(floorPairs(with_static, 2 * 64 + 2 * 16), 0u);
}

TEST(SpatialStatic, StaticTrianglesMustComeBeforeMovingOnes) {
    HierarchicalHash h({.particle_radius = 0.125});
    const Grid g = grid(2, 1.0, Vec3::Zero());
    h.beginStep();
    h.triangles().add(g.x, g.x, g.triangles, h.epsilon());
    EXPECT_THROW(h.addStaticTriangles(g.x, g.triangles), InputError);
}
