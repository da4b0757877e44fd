// The scalar field on the sparse grid (thesis sec. 7.2): one neighbour list per hash
// cell gives the naive evaluation's values; the grid follows the liquid; the
// calibrated fields put a flat layer's surface half a spacing above its particles.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "spatial/hierarchical_hash.h"
#include "surface/surface_extractor.h"

using namespace tomato;
using namespace tomato::surface;

namespace {
Vec3Array cloud(int n, std::uint64_t seed) {
    Rng rng(seed);
    Vec3Array x;
    for (int i = 0; i < n; ++i)
        x.push_back(rng.uniformVec(Vec3(-0.05, 0, -0.04), Vec3(0.07, 0.06, 0.05)));
    return x;
}
}  // namespace

TEST(SurfaceField, SharedListsGiveTheNaiveValues) {
    const Vec3Array x = cloud(1500, 5);
    for (FieldKind kind : {FieldKind::Thesis, FieldKind::ZhuBridson}) {
        SurfaceSettings s;
        s.support = 0.02;
        s.spacing = 0.008;
        s.voxel = 0.004;
        s.field = kind;
        s.visibility = false;
        spatial::HierarchicalHash h1, h2;
        SurfaceExtractor shared(s);
        s.evaluation = Evaluation::Naive;
        SurfaceExtractor naive(s);
        SurfaceMesh m1, m2;
        const SurfaceStats a = shared.extract(h1, x, {}, m1);
        const SurfaceStats b = naive.extract(h2, x, {}, m2);
        const SampleGrid &g1 = shared.grid(), &g2 = naive.grid();
        const int B = g1.blockSamples();
        long long compared = 0;
        for (Index blk = 0; blk < g1.blockCount(); ++blk) {
            const Index other = g2.findBlock(g1.block(blk));
            if (other < 0) {  // past the naive box: nothing there
                for (int l = 0; l < g1.samplesPerBlock(); ++l)
                    EXPECT_LE(g1.value[std::size_t(g1.flat(blk, l))], 0);
                continue;
            }
            for (int l = 0; l < g1.samplesPerBlock(); ++l) {
                const Real v1 = g1.evaluated[std::size_t(blk)]
                                    ? g1.value[std::size_t(g1.flat(blk, l))]
                                    : g1.outside();
                const Real v2 = g2.value[std::size_t(g2.flat(other, l))];
                EXPECT_NEAR(v1, v2, 1e-12 * (1 + std::abs(v2)));
                if (g1.evaluated[std::size_t(blk)]) {
                    EXPECT_EQ(g1.nearest[std::size_t(g1.flat(blk, l))],
                              g2.nearest[std::size_t(g2.flat(other, l))]);
                }
                ++compared;
            }
        }
        EXPECT_GT(compared, 1000);
        (void)B;
        // The same field gives the same mesh, and the shared lists evaluate fewer samples.
        ASSERT_EQ(m1.triangles.size(), m2.triangles.size());
        for (std::size_t i = 0; i < m1.positions.size(); ++i)
            EXPECT_NEAR((m1.positions[i] - m2.positions[i]).norm(), 0, 1e-12);
        EXPECT_LT(a.samples_evaluated, b.samples_evaluated);
    }
}

// Two far-apart droplets: the samples evaluated are those near the particles, not those
// of the box around both (the grid is sparse).
TEST(SurfaceField, CostFollowsTheLiquidNotItsBox) {
    SurfaceSettings s;
    s.support = 0.02;
    s.spacing = 0.01;
    s.voxel = 0.005;
    s.visibility = false;
    Vec3Array x = {Vec3(0, 0, 0), Vec3(0.005, 0.003, 0.002)};
    spatial::HierarchicalHash hash;
    SurfaceExtractor ex(s);
    SurfaceMesh m;
    const long long near = ex.extract(hash, x, {}, m).samples_evaluated;
    x.push_back(Vec3(1, 1, 1));
    const long long apart = ex.extract(hash, x, {}, m).samples_evaluated;
    // A third droplet one metre away adds about one droplet's samples, not a cubic metre's.
    EXPECT_LT(apart, 3 * near);
    EXPECT_GT(apart, near);
    const Real bbox_samples = std::pow(1.0 / s.voxel, 3);
    EXPECT_LT(Real(apart), 1e-3 * bbox_samples);
}

// A flat layer's surface: flat (Zhu-Bridson), half a spacing above the top particles.
TEST(SurfaceField, FlatLayerHasAFlatSurfaceHalfASpacingAbove) {
    const Real s = 0.01;
    Vec3Array x;
    for (int k = 0; k < 12; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 12; ++i) x.push_back(Vec3(i * s, j * s, k * s));
    SurfaceSettings st;
    st.support = 2 * s;
    st.spacing = s;
    st.voxel = s / 4;
    st.visibility = false;
    spatial::HierarchicalHash hash;
    SurfaceExtractor ex(st);
    SurfaceMesh m;
    ex.extract(hash, x, {}, m);
    // Top vertices away from the layer's edges.
    Real lo = 1e9, hi = -1e9;
    int n = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const Vec3& p = m.positions[i];
        if (p.y() < 3 * s || p.x() < 3 * s || p.x() > 8 * s || p.z() < 3 * s || p.z() > 8 * s)
            continue;
        lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
        EXPECT_GT(m.normals[i].y(), 0.99);
        ++n;
    }
    ASSERT_GT(n, 50);
    EXPECT_NEAR(lo, 3.5 * s, 0.1 * s);
    EXPECT_NEAR(hi, 3.5 * s, 0.1 * s);
    EXPECT_LT(hi - lo, 0.05 * s);  // flat: within a twentieth of a spacing
}
