// Marching cubes on the sparse grid (thesis sec. 7.1, 7.2): closed 2-manifolds, the
// analytic sphere, consistent ambiguous faces.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/rng.h"
#include "spatial/hierarchical_hash.h"
#include "surface/cube_triangulation.h"
#include "surface/surface_extractor.h"
#include "surface_mesh_checks.h"

using namespace tomato;
using namespace tomato::surface;

namespace {

SurfaceMesh extract(const Vec3Array& particles, SurfaceSettings s,
                    SurfaceExtractor** keep = nullptr) {
    static spatial::HierarchicalHash hash;
    static std::unique_ptr<SurfaceExtractor> ex;
    ex = std::make_unique<SurfaceExtractor>(s);
    SurfaceMesh m;
    ex->extract(hash, particles, {}, m);
    if (keep) *keep = ex.get();
    return m;
}

// The iso radius of the exact field along a direction from c (bisection on g).
Real isoRadius(const FieldParameters& f, const Vec3Array& x, const Vec3& c, const Vec3& dir,
               Real hi) {
    std::vector<Index> all(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) all[i] = Index(i);
    Real lo = 0;
    for (int it = 0; it < 60; ++it) {
        const Real mid = (lo + hi) / 2;
        const Vec3 p = c + mid * dir;
        (fieldSums(f, p, x, all).value(f, p) > 0 ? lo : hi) = mid;
    }
    return lo;
}

}  // namespace

TEST(SurfaceMarchingCubes, SingleParticleGivesAClosedSphere) {
    for (FieldKind kind : {FieldKind::ZhuBridson, FieldKind::Thesis}) {
        SurfaceSettings s;
        s.support = 0.04;
        s.spacing = 0.02;
        s.voxel = 0.0015;
        s.field = kind;
        if (kind == FieldKind::Thesis) s.iso = 0.5;  // a lone particle: sqrt(1 - r^2/h^2) = 0.5
        const Vec3 c(0.013, -0.021, 0.0072);
        SurfaceExtractor* ex = nullptr;
        const SurfaceMesh m = extract({c}, s, &ex);
        const Real radius =
            kind == FieldKind::Thesis ? s.support * std::sqrt(0.75) : ex->field().particle_radius;
        ASSERT_GT(m.triangles.size(), 20u);
        const auto t = surface_checks::topology(m);
        EXPECT_TRUE(t.closed);
        EXPECT_TRUE(t.oriented);
        EXPECT_FALSE(t.degenerate_index);
        EXPECT_EQ(t.euler(), 2);
        // Vertices lie on the sphere to within the interpolation error, normals point out.
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            EXPECT_NEAR((m.positions[i] - c).norm(), radius, 0.25 * s.voxel);
            EXPECT_GT(m.normals[i].dot((m.positions[i] - c).normalized()), 0.95);
        }
        EXPECT_NEAR(meshVolume(m), 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3),
                    0.05 * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3));
    }
}

TEST(SurfaceMarchingCubes, BallIsAClosedManifoldWithTheAnalyticAreaAndVolume) {
    const Real s = 0.01, R = 6 * s;
    Vec3Array x;
    for (int k = -6; k <= 6; ++k)
        for (int j = -6; j <= 6; ++j)
            for (int i = -6; i <= 6; ++i)
                if (Vec3(i, j, k).norm() * s <= R)
                    x.push_back(Vec3(i, j, k) * s + Vec3(0.3, 0.2, 0.1));
    SurfaceSettings st;
    st.support = 2 * s;
    st.spacing = s;
    st.voxel = s / 4;  // a fine grid
    SurfaceExtractor* ex = nullptr;
    const SurfaceMesh m = extract(x, st, &ex);
    const auto t = surface_checks::topology(m);
    EXPECT_TRUE(t.closed);
    EXPECT_TRUE(t.oriented);
    EXPECT_EQ(t.euler(), 2);
    // The analytic sphere: the exact field's iso radius, averaged over directions.
    Rng rng(7);
    std::normal_distribution<Real> normal;
    Real mean = 0;
    const int n = 200;
    for (int k = 0; k < n; ++k) {
        Vec3 d(normal(rng.engine()), normal(rng.engine()), normal(rng.engine()));
        mean += isoRadius(ex->field(), x, Vec3(0.3, 0.2, 0.1), d.normalized(), 2 * R) / n;
    }
    const Real area = 4 * std::numbers::pi * mean * mean, volume = area * mean / 3;
    EXPECT_NEAR(meshArea(m), area, 0.05 * area);
    EXPECT_NEAR(meshVolume(m), volume, 0.05 * volume);
    // And it is the liquid's own volume, s^3 per particle, where the field is calibrated.
    EXPECT_NEAR(meshVolume(m), Real(x.size()) * s * s * s, 0.15 * Real(x.size()) * s * s * s);
}

// Random values on the sparse grid, half of the samples inside: ambiguous faces on every
// side. Each is cut the same way from both cubes that share it, so the surface of any
// field is closed and oriented.
TEST(SurfaceMarchingCubes, RandomFieldsGiveClosedOrientedSurfaces) {
    Rng rng(3);
    for (int trial = 0; trial < 6; ++trial) {
        SampleGrid g;
        Vec3Array seeds;
        for (int i = 0; i < 5; ++i)
            seeds.push_back(Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * 0.05);
        g.build(seeds, 0.02, 0.004, 2 + trial % 3, -1);
        // Only blocks with all their neighbours hold values (as the field's blocks do:
        // the grid reaches a layer of blocks past any inside sample).
        for (Index b = 0; b < g.blockCount(); ++b) {
            bool inner = true;
            for (int k = 0; k < 27; ++k)
                inner &= g.neighbour(b, k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1) >= 0;
            g.evaluated[std::size_t(b)] = inner;
        }
        for (Real& v : g.value) v = rng.uniform(-1, 1);
        MarchingCubes mc;
        SurfaceMesh m;
        mc.extract(g, m);
        ASSERT_GT(m.triangles.size(), 1000u);
        const auto t = surface_checks::topology(m);
        EXPECT_TRUE(t.closed) << trial;
        EXPECT_TRUE(t.oriented) << trial;
        EXPECT_FALSE(t.degenerate_index) << trial;
        // The cube-by-cube volume is the mesh's.
        EXPECT_NEAR(MarchingCubes::enclosedVolume(g, g.value), meshVolume(m), 1e-12);
    }
}

// The table itself: every corner pattern with every saddle decision gives loops whose
// edges pair up (each crossing edge appears in exactly one loop), and no triangle names an
// edge without a sign change.
TEST(SurfaceMarchingCubes, EveryCaseUsesExactlyTheCrossingEdges) {
    Rng rng(11);
    for (int config = 1; config < 255; ++config)
        for (int trial = 0; trial < 8; ++trial) {
            Real g[8];
            for (int c = 0; c < 8; ++c)
                g[c] = ((config >> c) & 1) ? 0.1 + rng.uniform() : -0.1 - rng.uniform();
            const CubeTriangles& t = cubeTriangles(g);
            int uses[12] = {};
            for (int i = 0; i < t.count; ++i) {
                for (int e : t.edges[std::size_t(i)])
                    if (e < 12) ++uses[e];
                // No triangle lies in a cube face: its inner edges would be made twice.
                for (int axis = 0; axis < 3; ++axis)
                    for (int side = 0; side < 2; ++side) {
                        bool all = true;
                        for (int e : t.edges[std::size_t(i)])
                            all &= e < 12 && kCubeEdgeAxis[e] != axis &&
                                   ((kCubeEdgeCorner[e] >> axis) & 1) == side;
                        EXPECT_FALSE(all) << config;
                    }
            }
            for (int e = 0; e < 12; ++e) {
                const int a = kCubeEdgeCorner[e], b = a | (1 << kCubeEdgeAxis[e]);
                const bool crossing = ((config >> a) & 1) != ((config >> b) & 1);
                EXPECT_EQ(uses[e] > 0, crossing) << config << " edge " << e;
            }
        }
}
