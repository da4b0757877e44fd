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
#include "spatial/prime.h"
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
MovingScene randomScene(Rng& rng, int n_triangles, int n_particles) {
    MovingScene s;
    for (int t = 0; t < n_triangles; ++t) {
        const Vec3 c = rng.uniformVec(Vec3(-3, -3, -3), Vec3(3, 3, 3));
        const Real size = std::pow(10.0, rng.uniform(-2, 0.3));
        const Vec3 move = rng.uniformVec(Vec3::Constant(-0.2), Vec3::Constant(0.2));
        const Index base = Index(s.x0.size());
        for (int v = 0; v < 3; ++v) {
            const Vec3 p = c + size * rng.uniformVec(Vec3::Constant(-0.5), Vec3::Constant(0.5));
            s.x0.push_back(p);
            s.x1.push_back(p + move +
                           0.1 * size * rng.uniformVec(Vec3::Constant(-1), Vec3::Constant(1)));
        }
        s.triangles.push_back({base, base + 1, base + 2});
    }
    for (int i = 0; i < n_particles; ++i) {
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
                ASSERT_TRUE(got.count({i, t}))
                    << what << ": missed point " << i << " triangle " << t;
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
                EXPECT_EQ(std::abs(v.x - last.x) + std::abs(v.y - last.y) + std::abs(v.z - last.z),
                          1);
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
        HierarchicalHash h({.particle_radius = 0.01, .epsilon = 1e-6});
        expectCoverage(h, s, true, "hierarchical particles");
        HierarchicalHash v({.particle_radius = 0.01, .epsilon = 1e-6});
        expectCoverage(v, s, false, "hierarchical vertices");
        // Particle class larger than the smallest triangles: they are stored in C^p.
        HierarchicalHash coarse({.particle_radius = 0.3, .epsilon = 1e-6});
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
    HierarchicalHash h({.particle_radius = 0.1, .epsilon = 1e-9});
    h.beginStep();
    h.triangles().add(x, x, tris, h.epsilon());
    h.insertTriangles();
    EXPECT_EQ(h.classExponents(),
              (std::vector<int>{3, 2, -1, -3}));  // sentinel 2^3 first, C^p last
    EXPECT_EQ(h.particleClassExponent(), -3);
    // One prime table per class, each at least the class's elements (>= 61 cells).
    ASSERT_EQ(h.tableSizes().size(), 4u);
    for (std::uint64_t m : h.tableSizes()) {
        EXPECT_GE(m, 61u);
        EXPECT_EQ(nextPrime(m), m);
    }
}

TEST(SpatialBroadPhase, TriangleOutgrowingTheSentinelAddsAClass) {
    Rng rng(14);
    MovingScene s = randomScene(rng, 100, 300);
    HierarchicalHash h({.particle_radius = 0.01, .epsilon = 1e-6});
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
    HierarchicalHash h({.particle_radius = 0.05, .epsilon = 1e-6});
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

namespace {

// A crumpled, moving sheet: a grid of shared vertices (each in up to 6 triangles), every
// vertex moving on its own, some fast, over a few cells of the smallest class.
MovingScene crumpledSheet(Rng& rng, int n, Real size) {
    MovingScene s;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const Vec3 p(size * i / n, 0.3 * size * std::sin(0.7 * i) * std::cos(0.5 * j),
                         size * j / n);
            s.x0.push_back(p + rng.uniformVec(Vec3::Constant(-0.02), Vec3::Constant(0.02)) * size);
            const Real speed = (i + j) % 9 == 0 ? 0.3 : 0.02;
            s.x1.push_back(s.x0.back() +
                           speed * size * rng.uniformVec(Vec3::Constant(-1), Vec3::Constant(1)));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = j * (n + 1) + i;
            s.triangles.push_back({a, a + 1, a + n + 1});
            s.triangles.push_back({a + 1, a + n + 2, a + n + 1});
        }
    return s;
}

bool ownsVertex(const TriangleIndices& t, Index v) { return t[0] == v || t[1] == v || t[2] == v; }

// Vertex queries with the mesh: no pair with an own triangle, every pair whose path
// meets another triangle's box present, and every pair emitted has overlapping boxes.
template <class Hash>
void expectVertexPairsWithOwnFilter(Hash& hash, const MovingScene& other, const MovingScene& sheet,
                                    const char* what) {
    hash.beginStep();
    const Index first_other =
        hash.triangles().add(other.x0, other.x1, other.triangles, hash.epsilon());
    const Index first_sheet =
        hash.triangles().add(sheet.x0, sheet.x1, sheet.triangles, hash.epsilon());
    hash.insertTriangles();
    std::vector<CandidatePair> pairs;
    hash.collectVertexCandidates(sheet.x0, sheet.x1, sheet.triangles, first_sheet, pairs);
    std::set<std::pair<Index, Index>> got;
    const auto& boxes = hash.triangles().boxes();
    for (const CandidatePair& c : pairs) {
        ASSERT_TRUE(got.insert({c.point, c.triangle}).second) << what << ": duplicate pair";
        const Index k = c.triangle - first_sheet;
        if (k >= 0 && k < Index(sheet.triangles.size())) {
            ASSERT_FALSE(ownsVertex(sheet.triangles[k], c.point))
                << what << ": vertex paired with its own triangle";
        }
        const Vec3 lo = sheet.x0[c.point].cwiseMin(sheet.x1[c.point]),
                   hi = sheet.x0[c.point].cwiseMax(sheet.x1[c.point]);
        ASSERT_TRUE(pathMeetsBox(lo, hi, boxes[c.triangle]))
            << what << ": pair whose boxes do not overlap";
    }
    int sheet_contacts = 0, other_contacts = 0, own_skipped = 0;
    for (Index v = 0; v < Index(sheet.x0.size()); ++v)
        for (Index t = 0; t < Index(boxes.size()); ++t) {
            if (!segmentMeetsBox(sheet.x0[v], sheet.x1[v], boxes[t])) continue;
            const Index k = t - first_sheet;
            const bool in_sheet = k >= 0 && k < Index(sheet.triangles.size());
            if (in_sheet && ownsVertex(sheet.triangles[k], v)) {
                ++own_skipped;
                continue;
            }
            (in_sheet ? sheet_contacts : other_contacts) += 1;
            ASSERT_TRUE(got.count({v, t}))
                << what << ": missed vertex " << v << " triangle " << t
                << (in_sheet ? " (same mesh, not its own)" : " (other mesh)");
        }
    EXPECT_EQ(first_other, 0);
    // The sheet's vertices meet other triangles of the sheet and the other mesh, and
    // each meets its own triangles' boxes (those are the pairs filtered out).
    EXPECT_GT(sheet_contacts, 50) << what;
    EXPECT_GT(other_contacts, 10) << what;
    EXPECT_GT(own_skipped, int(sheet.x0.size())) << what;
}

}  // namespace

TEST(SpatialBroadPhase, OwnTrianglesAreFilteredAndNoOtherContactIsDropped) {
    Rng rng(16);
    for (int trial = 0; trial < 2; ++trial) {
        MovingScene other = randomScene(rng, 200, 0);
        const MovingScene sheet = crumpledSheet(rng, 14, 2.0);
        HierarchicalHash h({.particle_radius = 0.02, .epsilon = 1e-6});
        expectVertexPairsWithOwnFilter(h, other, sheet, "hierarchical");
        for (int e = -3; e <= 1; e += 2) {
            UniformHash u(std::ldexp(1.0, e));
            expectVertexPairsWithOwnFilter(u, other, sheet, "uniform");
        }
    }
}

// Both structures emit exactly the pairs between the segment-meets-box set and the
// box-overlap set, for every class layout: the hierarchical hash, which skips classes by
// child flags and walks each larger cell once per path, loses nothing against brute force
// and against the uniform hash.
TEST(SpatialBroadPhase, ClassSkippingGivesThePairsOfBruteForce) {
    Rng rng(17);
    const MovingScene s = randomScene(rng, 300, 500);
    auto pairs_of = [&](auto& hash) {
        hash.beginStep();
        hash.triangles().add(s.x0, s.x1, s.triangles, hash.epsilon());
        hash.insertTriangles();
        std::vector<CandidatePair> pairs;
        hash.collectParticleCandidates(s.p0, s.p1, pairs);
        std::set<std::pair<Index, Index>> got;
        for (const CandidatePair& c : pairs) got.insert({c.point, c.triangle});
        EXPECT_EQ(got.size(), pairs.size());
        return got;
    };
    for (const Real r : {0.01, 0.06, 0.3}) {
        HierarchicalHash h({.particle_radius = r, .epsilon = 1e-6});
        const auto got = pairs_of(h);
        const auto& boxes = h.triangles().boxes();
        int meets = 0;
        for (Index i = 0; i < Index(s.p0.size()); ++i)
            for (Index t = 0; t < Index(boxes.size()); ++t) {
                const Vec3 lo = s.p0[i].cwiseMin(s.p1[i]), hi = s.p0[i].cwiseMax(s.p1[i]);
                const bool overlap = pathMeetsBox(lo, hi, boxes[t]);
                if (segmentMeetsBox(s.p0[i], s.p1[i], boxes[t])) {
                    ++meets;
                    ASSERT_TRUE(got.count({i, t})) << "r " << r << ": missed " << i << " " << t;
                }
                if (!overlap) {
                    ASSERT_FALSE(got.count({i, t}))
                        << "r " << r << ": box-disjoint pair " << i << " " << t;
                }
            }
        EXPECT_GT(meets, 50);
        EXPECT_GE(h.classExponents().size(), 3u);
        // The uniform hash finds the same true contacts (all of them, in every layout).
        UniformHash u(0.25);
        const auto from_uniform = pairs_of(u);
        for (const auto& pr : from_uniform)
            if (segmentMeetsBox(s.p0[pr.first], s.p1[pr.first], boxes[pr.second])) {
                EXPECT_TRUE(got.count(pr));
            }
    }
}
