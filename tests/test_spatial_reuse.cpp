// The structures are reused across steps without allocating after warm-up (no
// allocation inside a time step, docs/architecture.md). Allocations are counted by
// replacing the global operator new in this test program.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

#include "core/rng.h"
#include "spatial/hierarchical_hash.h"
#include "spatial/uniform_hash.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
    ++g_allocations;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace tomato;
using namespace tomato::spatial;

namespace {
// A cloth-like sheet of triangles waving, and particles falling through it.
struct Scene {
    Vec3Array cloth0, cloth1, p0, p1;
    std::vector<TriangleIndices> triangles;
    Scene() {
        const int n = 24;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) cloth0.push_back(Vec3(i * 0.1, 0, j * 0.1));
        for (int j = 0; j + 1 < n; ++j)
            for (int i = 0; i + 1 < n; ++i) {
                const Index a = j * n + i;
                triangles.push_back({a, a + 1, a + n});
                triangles.push_back({a + 1, a + n + 1, a + n});
            }
        Rng rng(21);
        for (int k = 0; k < 1500; ++k)
            p0.push_back(rng.uniformVec(Vec3(0, 0.05, 0), Vec3(2.3, 0.6, 2.3)));
        cloth1 = cloth0;
        p1 = p0;
    }
    void advance(int step) {
        cloth0 = cloth1;
        for (std::size_t v = 0; v < cloth1.size(); ++v)
            cloth1[v].y() = 0.02 * std::sin(0.3 * step + cloth1[v].x() * 3);
        p0 = p1;
        for (Vec3& p : p1) p.y() -= 0.004;
    }
};
}  // namespace

TEST(SpatialReuse, HierarchicalHashStepsWithoutAllocationAfterWarmUp) {
    Scene s;
    HierarchicalHash h({.particle_radius = 0.06, .epsilon = 1e-6});
    NeighbourLists lists;
    std::vector<CandidatePair> pairs;
    std::vector<Index> near;
    auto step = [&](int k) {
        s.advance(k);
        h.beginStep();
        h.triangles().add(s.cloth0, s.cloth1, s.triangles, h.epsilon());
        h.insertTriangles();
        pairs.clear();
        h.collectParticleCandidates(s.p0, s.p1, pairs);
        h.collectVertexCandidates(s.cloth0, s.cloth1, pairs);
        h.build(s.p1, 0.06, lists);
        near.clear();
        AABB box;
        box.expand(s.p1[0]);
        h.particlesNearBox(box, 0.06, near);
    };
    for (int k = 0; k < 3; ++k) step(k);
    pairs.reserve(2 * pairs.capacity());
    near.reserve(1024);
    const long before = g_allocations.load();
    for (int k = 3; k < 10; ++k) step(k);
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_GT(pairs.size(), 0u);
    EXPECT_GT(lists.indices.size(), s.p1.size());
}

TEST(SpatialReuse, UniformHashStepsWithoutAllocationAfterWarmUp) {
    Scene s;
    UniformHash u(0.125);
    NeighbourLists lists;
    std::vector<CandidatePair> pairs;
    auto step = [&](int k) {
        s.advance(k);
        u.beginStep();
        u.triangles().add(s.cloth0, s.cloth1, s.triangles, u.epsilon());
        u.insertTriangles();
        pairs.clear();
        u.collectParticleCandidates(s.p0, s.p1, pairs);
        u.build(s.p1, 0.06, lists);
    };
    for (int k = 0; k < 3; ++k) step(k);
    // The caller's pair vector: the paths of the first steps meet no triangle box (the
    // pairs are filtered by path box), so give it room rather than 2x an empty capacity.
    pairs.reserve(std::max<std::size_t>(2 * pairs.capacity(), 4096));
    lists.indices.reserve(2 * lists.indices.capacity());
    const long before = g_allocations.load();
    for (int k = 3; k < 10; ++k) step(k);
    EXPECT_EQ(g_allocations.load() - before, 0);
}
