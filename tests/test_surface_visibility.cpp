// The visibility correction against membranes (thesis sec. 7.3, Algorithms 3 and 4,
// figs. 7.3-7.5) and the volume restoration that goes with it.
#include <gtest/gtest.h>

#include <cmath>

#include "spatial/hierarchical_hash.h"
#include "surface/surface_extractor.h"
#include "surface_mesh_checks.h"

using namespace tomato;
using namespace tomato::surface;

namespace {

// A square membrane of two triangles: corner, and the two edge vectors.
struct Membrane {
    Vec3Array x;
    std::vector<spatial::TriangleIndices> tris;
    Membrane(const Vec3& o, const Vec3& u, const Vec3& v) {
        x = {o, o + u, o + u + v, o + v};
        tris = {{0, 1, 2}, {0, 2, 3}};
    }
    TriangleView view() const { return {&x, &tris}; }
};

SurfaceSettings settings(bool visibility, bool keep_volume = true) {
    SurfaceSettings s;
    s.support = 0.04;
    s.spacing = 0.02;
    s.voxel = 0.0025;
    s.visibility = visibility;
    s.keep_volume = keep_volume;
    return s;
}

struct Outcome {
    SurfaceMesh mesh;
    SurfaceStats stats;
    Real radius = 0;
};

Outcome run(const Vec3Array& particles, const std::vector<TriangleView>& membranes,
            const SurfaceSettings& s) {
    spatial::HierarchicalHash hash;
    SurfaceExtractor ex(s);
    Outcome r;
    r.stats = ex.extract(hash, particles, membranes, r.mesh);
    r.radius = ex.field().particle_radius;
    return r;
}

Real lowest(const SurfaceMesh& m, int axis) {
    Real lo = 1e9;
    for (const Vec3& p : m.positions) lo = std::min(lo, p[axis]);
    return lo;
}

}  // namespace

// Figs. 7.4 and 7.5: a particle resting on the floor (a membrane, no thickness), closer
// to it than its sphere's radius.
TEST(SurfaceVisibility, ParticleOnTheFloorStaysAboveIt) {
    const Membrane floor(Vec3(-1, 0, -1), Vec3(0, 0, 2), Vec3(2, 0, 0));
    const Vec3Array particle = {Vec3(0.0013, 0.005, -0.0021)};
    const Outcome off = run(particle, {floor.view()}, settings(false));
    const Outcome on = run(particle, {floor.view()}, settings(true, false));
    ASSERT_GT(off.radius, 0.01);  // the sphere reaches well below the floor
    EXPECT_LT(lowest(off.mesh, 1), -0.5 * off.radius);
    EXPECT_EQ(off.stats.samples_corrected, 0);
    EXPECT_GE(lowest(on.mesh, 1), -1e-9);
    EXPECT_GT(on.stats.samples_corrected, 0);
    // The corrected surface is still closed: its bottom lies on the floor.
    const auto t = surface_checks::topology(on.mesh);
    EXPECT_TRUE(t.closed);
    EXPECT_TRUE(t.oriented);
    int on_floor = 0;
    for (const Vec3& p : on.mesh.positions) on_floor += std::abs(p.y()) < 1e-9;
    EXPECT_GT(on_floor, 10);
    // What the correction removed is the cap below the floor.
    EXPECT_LT(on.stats.volume, 0.9 * on.stats.volume_uncorrected);
}

// The restoration gives the removed volume back on the liquid's side.
TEST(SurfaceVisibility, VolumeRestorationKeepsTheVolumeInTheFloorCase) {
    const Membrane floor(Vec3(-1, 0, -1), Vec3(0, 0, 2), Vec3(2, 0, 0));
    const Vec3Array particle = {Vec3(0.0013, 0.005, -0.0021)};
    const Outcome lost = run(particle, {floor.view()}, settings(true, false));
    const Outcome kept = run(particle, {floor.view()}, settings(true, true));
    const Real v0 = kept.stats.volume_uncorrected;
    EXPECT_GT(std::abs(lost.stats.volume - v0), 0.1 * v0);  // without it, far more than 2 % goes
    EXPECT_NEAR(kept.stats.volume, v0, 0.02 * v0);
    EXPECT_GT(kept.stats.volume_raise, 0);
    EXPECT_GE(lowest(kept.mesh, 1), -1e-9);  // still above the floor
    const auto t = surface_checks::topology(kept.mesh);
    EXPECT_TRUE(t.closed);
    // A small liquid body on the floor: the same.
    Vec3Array block;
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 4; ++i) block.push_back(Vec3(i * 0.02, 0.004 + j * 0.02, k * 0.02));
    const Outcome b = run(block, {floor.view()}, settings(true, true));
    EXPECT_NEAR(b.stats.volume, b.stats.volume_uncorrected, 0.02 * b.stats.volume_uncorrected);
    EXPECT_GE(lowest(b.mesh, 1), -1e-9);
}

// Fig. 7.3: a particle in the corner of a box whose walls have no thickness.
TEST(SurfaceVisibility, ParticleInABoxCornerStaysInside) {
    const Membrane floor(Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 0));
    const Membrane wall_x(Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1));
    const Membrane wall_z(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
    const std::vector<TriangleView> box = {floor.view(), wall_x.view(), wall_z.view()};
    const Vec3Array particle = {Vec3(0.006, 0.005, 0.007)};
    const Outcome off = run(particle, box, settings(false));
    for (int a = 0; a < 3; ++a) EXPECT_LT(lowest(off.mesh, a), -0.003) << a;
    for (bool keep : {false, true}) {
        const Outcome on = run(particle, box, settings(true, keep));
        for (int a = 0; a < 3; ++a) EXPECT_GE(lowest(on.mesh, a), -1e-9) << a << keep;
        EXPECT_TRUE(surface_checks::topology(on.mesh).closed);
    }
}

// Liquid resting on a cloth that sags and then sags further: no vertex of its surface
// lies under the cloth.
TEST(SurfaceVisibility, LiquidOnADeformingClothStaysOnItsSide) {
    const int n = 24;
    const Real size = 0.3;
    for (Real sag : {0.02, 0.05}) {
        auto height = [&](Real x, Real z) {
            return sag * (x * x + z * z) / (0.25 * size * size) - sag;
        };
        Vec3Array cloth;
        std::vector<spatial::TriangleIndices> tris;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const Real x = -size / 2 + size * i / n, z = -size / 2 + size * j / n;
                cloth.push_back(Vec3(x, height(x, z), z));
            }
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const Index a = j * (n + 1) + i;
                tris.push_back({a, a + n + 1, a + 1});
                tris.push_back({a + 1, a + n + 1, a + n + 2});
            }
        // Particles resting on the cloth, a few mm above it.
        Vec3Array liquid;
        for (int k = -3; k <= 3; ++k)
            for (int i = -3; i <= 3; ++i)
                for (int j = 0; j < 2; ++j) {
                    const Real x = i * 0.015, z = k * 0.015;
                    liquid.push_back(Vec3(x, height(x, z) + 0.004 + j * 0.015, z));
                }
        const Outcome r = run(liquid, {{&cloth, &tris}}, settings(true));
        ASSERT_GT(r.stats.samples_corrected, 0);
        // The cloth's height under a point: its triangle there, interpolated.
        auto clothHeight = [&](Real x, Real z) {
            const Real u = (x + size / 2) / size * n, w = (z + size / 2) / size * n;
            const int i = int(std::floor(u)), j = int(std::floor(w));
            const Real fu = u - i, fw = w - j;
            const Real h00 = cloth[std::size_t(j * (n + 1) + i)].y(),
                       h10 = cloth[std::size_t(j * (n + 1) + i + 1)].y(),
                       h01 = cloth[std::size_t((j + 1) * (n + 1) + i)].y(),
                       h11 = cloth[std::size_t((j + 1) * (n + 1) + i + 1)].y();
            // Triangles (a, a+n+1, a+1) and (a+1, a+n+1, a+n+2): split along fu + fw = 1.
            if (fu + fw <= 1) return h00 + fu * (h10 - h00) + fw * (h01 - h00);
            return h11 + (1 - fu) * (h01 - h11) + (1 - fw) * (h10 - h11);
        };
        int below = 0;
        for (const Vec3& p : r.mesh.positions) below += p.y() < clothHeight(p.x(), p.z()) - 1e-9;
        EXPECT_EQ(below, 0) << "sag " << sag;
        const Outcome off = run(liquid, {{&cloth, &tris}}, settings(false));
        int below_off = 0;
        for (const Vec3& p : off.mesh.positions)
            below_off += p.y() < clothHeight(p.x(), p.z()) - 1e-9;
        EXPECT_GT(below_off, 0) << "sag "
                                << sag;  // without the correction the surface sinks through
    }
}
