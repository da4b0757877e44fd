// Broad phase of the hierarchical and uniform hashes (thesis sec. 5.3.3): candidate
// (particle|vertex, triangle) pairs cover every pair whose point path meets the
// triangle's swept, enlarged box; classes follow eq. 5.1; a triangle that outgrows the
// sentinel adds a class; voxel traversal misses no voxel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/rng.h"
#include "spatial/hierarchical_hash.h"
#include "spatial/uniform_hash.h"
#include "spatial/voxel_traversal.h"

using namespace tomato;
using namespace tomato::spatial;

namespace {

// Segment a -> b against a closed box (slab test): the brute-force "CCD-ish" reference.
bool segmentMeetsBox(const Vec3& a, const Vec3& b, const AABB& box) {
    Real t0 = 0, t1 = 1;
    for (int k = 0; k < 3; ++k) {
        const Real d = b[k] - a[k];
        if (d == 0) {
            if (a[k] < box.min[k] || a[k] > box.max[k]) return false;
            continue;
        }
        Real ta = (box.min[k] - a[k]) / d, tb = (box.max[k] - a[k]) / d;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) return false;
    }
    return true;
}

struct MovingScene {
    Vec3Array x0, x1;  // triangle vertices at t and t + dt
    std::vector<TriangleIndices> triangles;
    Vec3Array p0, p1;  // particle (or vertex) paths
};

// Random triangles of sizes over three orders of magnitude, each vertex moving on its
// own (the triangles deform), and particles, some fast enough to cross many voxels.
MovingScene randomScene(Rng& rng, int nTriangles, int nParticles) {
    MovingScene s;
    for (int t = 0; t < nTriangles; ++t) {
        const Vec3 c = rng.uniformVec(Vec3(-3, -3, -3), Vec3(3, 3, 3));
        const Real size = std::pow(10.0, rng.uniform(-2, 0.3));
        const Vec3 move = rng.uniformVec(Vec3::Constant(-0.2), Vec3::Constant(0.2));
        const Index base = Index(s.x0.size());
        for (int v = 0; v < 3; ++v) {
            const Vec3 p = c + size * rng.uniformVec(Vec3::Constant(-0.5), Vec3::Constant(0.5));
            s.x0.push_back(p);
            s.x1.push_back(p + move + 0.1 * size * rng.uniformVec(Vec3::Constant(-1), Vec3::Constant(1)));
        }
        s.triangles.push_back({base, base + 1, base + 2});
    }
    for (int i = 0; i < nParticles; ++i) {
        const Vec3 a = rng.uniformVec(Vec3(-3.5, -3.5, -3.5), Vec3(3.5, 3.5, 3.5));
        const Real speed = i % 10 == 0 ? 3.0 : 0.05;  // one in ten crosses dozens of voxels
        s.p0.push_back(a);
        s.p1.push_back(a + speed * rng.uniformVec(Vec3::Constant(-1), Vec3::Constant(1)));
    }
    return s;
}

template <class Hash>
void expectCoverage(Hash& hash, const MovingScene& s, bool particles, const char* what) {
    hash.beginStep();
    hash.triangles().add(s.x0, s.x1, s.triangles, hash.epsilon());
    hash.insertTriangles();
    std::vector<CandidatePair> pairs;
    if (particles)
        hash.collectParticleCandidates(s.p0, s.p1, pairs);
    else
        hash.collectVertexCandidates(s.p0, s.p1, pairs);
    std::set<std::pair<Index, Index>> got;
    for (const CandidatePair& c : pairs) {
        EXPECT_TRUE(got.insert({c.point, c.triangle}).second) << what << ": duplicate pair";
    }
    const auto& boxes = hash.triangles().boxes();
    int colliding = 0;
    for (Index i = 0; i < Index(s.p0.size()); ++i)
        for (Index t = 0; t < Index(boxes.size()); ++t)
            if (segmentMeetsBox(s.p0[i], s.p1[i], boxes[t])) {
                ++colliding;
                ASSERT_TRUE(got.count({i, t})) << what << ": missed point " << i << " triangle " << t;
            }
    EXPECT_GT(colliding, 10) << "the scene should have real collisions";
}

}  // namespace

TEST(SpatialVoxelTraversal, VisitsEveryVoxelTheSegmentCrosses) {
    Rng rng(11);
    for (int k = 0; k < 300; ++k) {
        const Vec3 a = rng.uniformVec(Vec3::Constant(-3), Vec3::Constant(3));
        const Vec3 b = rng.uniformVec(Vec3::Constant(-3), Vec3::Constant(3));
        const Real cell = 0.25;
        std::set<std::tuple<VoxelIndex, VoxelIndex, VoxelIndex>> visited;
        Voxel last{};
        bool first = true;
        traverseVoxels(a, b, cell, [&](const Voxel& v) {
            if (!first) {  // face-connected steps
                EXPECT_EQ(std::abs(v.x - last.x) + std::abs(v.y - last.y) + std::abs(v.z - last.z), 1);
            }
            first = false;
            last = v;
            visited.insert({v.x, v.y, v.z});
        });
        EXPECT_EQ(last, voxelOf(b, 1 / cell));
        // Dense sampling of the segment: every sampled voxel was visited.
        for (int s = 0; s <= 4000; ++s) {
            const Vec3 p = a + (b - a) * (Real(s) / 4000);
            const Voxel v = voxelOf(p, 1 / cell);
            ASSERT_TRUE(visited.count({v.x, v.y, v.z})) << "segment " << k << " sample " << s;
        }
    }
}

TEST(SpatialBroadPhase, HierarchicalCoversEveryCollidingPair) {
    Rng rng(12);
    for (int trial = 0; trial < 3; ++trial) {
        const MovingScene s = randomScene(rng, 300, 400);
        HierarchicalHash h({.particleRadius = 0.01, .epsilon = 1e-6});
        expectCoverage(h, s, true, "hierarchical particles");
        HierarchicalHash v({.particleRadius = 0.01, .epsilon = 1e-6});
        expectCoverage(v, s, false, "hierarchical vertices");
        // Particle class larger than the smallest triangles: they are stored in C^p.
        HierarchicalHash coarse({.particleRadius = 0.3, .epsilon = 1e-6});
        expectCoverage(coarse, s, true, "hierarchical coarse C^p");
    }
}

TEST(SpatialBroadPhase, UniformCoversEveryCollidingPairAtEveryCellSize) {
    Rng rng(13);
    const MovingScene s = randomScene(rng, 150, 200);
    for (int e = -3; e <= 3; ++e) {
        UniformHash u(std::ldexp(1.0, e));
        expectCoverage(u, s, true, "uniform");
    }
}

TEST(SpatialBroadPhase, ClassesFollowEquation51WithSentinel) {
    // Triangles with boxes of largest edge 0.3 (dim -1) and 3 (dim 2); r = 0.1 (dim -3).
    Vec3Array x;
    std::vector<TriangleIndices> tris;
    for (const Real size : {0.3, 3.0}) {
        const Index b = Index(x.size());
        x.push_back(Vec3(0, 0, 0));
        x.push_back(Vec3(size, 0, 0));
        x.push_back(Vec3(0, size / 2, 0));
        tris.push_back({b, b + 1, b + 2});
    }
    HierarchicalHash h({.particleRadius = 0.1, .epsilon = 1e-9});
    h.beginStep();
    h.triangles().add(x, x, tris, h.epsilon());
    h.insertTriangles();
    EXPECT_EQ(h.classExponents(), (std::vector<int>{3, 2, -1, -3}));  // sentinel 2^3 first, C^p last
    EXPECT_EQ(h.particleClassExponent(), -3);
    EXPECT_GE(h.tableSize(), 2u);
}

TEST(SpatialBroadPhase, TriangleOutgrowingTheSentinelAddsAClass) {
    Rng rng(14);
    MovingScene s = randomScene(rng, 100, 300);
    HierarchicalHash h({.particleRadius = 0.01, .epsilon = 1e-6});
    expectCoverage(h, s, true, "before");
    const std::size_t before = h.classExponents().size();
    EXPECT_EQ(h.classesAddedAtRunTime(), 0);
    // One triangle stretched to 40 units, far beyond every class including the sentinel.
    const TriangleIndices& t = s.triangles[0];
    s.x1[t[0]] = Vec3(-20, -1, 0);
    s.x1[t[1]] = Vec3(20, 1, 0.5);
    s.x1[t[2]] = Vec3(0, 2, -1);
    expectCoverage(h, s, true, "after growing");
    EXPECT_EQ(h.classesAddedAtRunTime(), 1);
    EXPECT_GT(h.classExponents().size(), before);
    EXPECT_GE(h.classExponents().front(), 6);  // 2^6 = 64 > 40
}

TEST(SpatialBroadPhase, ParticlesAreInsertedVerticesAreNot) {
    Rng rng(15);
    const MovingScene s = randomScene(rng, 50, 100);
    HierarchicalHash h({.particleRadius = 0.05, .epsilon = 1e-6});
    h.beginStep();
    h.triangles().add(s.x0, s.x1, s.triangles, h.epsilon());
    h.insertTriangles();
    std::vector<CandidatePair> pairs;
    h.collectVertexCandidates(s.p0, s.p1, pairs);
    for (const Vec3& p : s.p1) {
        int found = 0;
        h.forEachParticleInCell(p, [&](Index) { ++found; });
        EXPECT_EQ(found, 0);
    }
    h.collectParticleCandidates(s.p0, s.p1, pairs);
    for (Index i = 0; i < Index(s.p1.size()); ++i) {
        bool found = false;
        h.forEachParticleInCell(s.p1[i], [&](Index j) { found = found || j == i; });
        EXPECT_TRUE(found) << "particle " << i;
    }
    // Next step: the timestamp makes last step's cells read as empty.
    h.beginStep();
    h.insertTriangles();
    int stale = 0;
    for (const Vec3& p : s.p1) h.forEachParticleInCell(p, [&](Index) { ++stale; });
    EXPECT_EQ(stale, 0);
}
