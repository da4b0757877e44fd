// Kernels of thesis 9.1 (eqs. 9.2, 9.6): normalisation and gradients; the fluid's
// neighbour search against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rng.h"
#include "fluid/dfsph_pair_loops.h"
#include "fluid/kernels.h"
#include "spatial/hierarchical_hash.h"

using namespace tomato;
using namespace tomato::fluid;

namespace {

// Integral of a radial function over the ball of radius h (Simpson in r).
template <class F>
Real radialIntegral(F W, Real h, int n = 20000) {
    Real sum = 0;
    const Real dr = h / n;
    for (int k = 0; k <= n; ++k) {
        const Real r = k * dr;
        const Real w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        sum += w * 4 * std::numbers::pi * r * r * W(r);
    }
    return sum * dr / 3;
}

constexpr Real h = 0.05;

Vec3 fdGrad(auto W, const Vec3& x) {
    const Real e = 1e-7;
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
        Vec3 p = x, m = x;
        p[a] += e, m[a] -= e;
        g[a] = (W(p) - W(m)) / (2 * e);
    }
    return g;
}

Real fdLaplacian(auto W, const Vec3& x) {
    const Real e = 1e-5;
    Real l = 0;
    for (int a = 0; a < 3; ++a) {
        Vec3 p = x, m = x;
        p[a] += e, m[a] -= e;
        l += (W(p) - 2 * W(x) + W(m)) / (e * e);
    }
    return l;
}

std::vector<Vec3> samplePoints() {
    Rng rng(3);
    std::vector<Vec3> pts;
    while (pts.size() < 50) {
        const Vec3 x = rng.uniformVec(Vec3::Constant(-h), Vec3::Constant(h));
        const Real r = x.norm();
        if (r > 0.05 * h && r < 0.95 * h && std::abs(r - 0.5 * h) > 0.01 * h) pts.push_back(x);
    }
    return pts;
}

}  // namespace

TEST(FluidKernels, AreNormalised) {
    Poly6Kernel p(h);
    SpikyKernel s(h);
    ViscosityKernel v(h);
    CubicSplineKernel c(h);
    EXPECT_NEAR(radialIntegral([&](Real r) { return p.W(r * r); }, h), 1.0, 1e-6);
    EXPECT_NEAR(radialIntegral([&](Real r) { return s.W(r); }, h), 1.0, 1e-6);
    EXPECT_NEAR(radialIntegral([&](Real r) { return v.W(r); }, h), 1.0, 1e-4);
    EXPECT_NEAR(radialIntegral([&](Real r) { return c.W(r); }, h), 1.0, 1e-6);
    EXPECT_EQ(p.W(h * h * 1.01), 0);
    EXPECT_EQ(c.W(h * 1.01), 0);
    EXPECT_EQ(s.W(h), 0);
}

TEST(FluidKernels, GradientsMatchFiniteDifferences) {
    Poly6Kernel p(h);
    SpikyKernel s(h);
    CubicSplineKernel c(h);
    for (const Vec3& x : samplePoints()) {
        const Vec3 gp = fdGrad([&](const Vec3& y) { return p.W(y.squaredNorm()); }, x);
        const Vec3 gs = fdGrad([&](const Vec3& y) { return s.W(y.norm()); }, x);
        const Vec3 gc = fdGrad([&](const Vec3& y) { return c.W(y.norm()); }, x);
        EXPECT_LT((p.grad(x, x.squaredNorm()) - gp).norm(), 1e-5 * gp.norm() + 1e-3);
        EXPECT_LT((s.grad(x, x.norm()) - gs).norm(), 1e-5 * gs.norm() + 1e-3);
        EXPECT_LT((c.grad(x, x.norm()) - gc).norm(), 1e-5 * gc.norm() + 1e-3);
        EXPECT_NEAR(c.dW(x.norm()), gc.dot(x.normalized()), 1e-5 * gc.norm() + 1e-3);
    }
}

TEST(FluidKernels, LaplaciansMatchFiniteDifferences) {
    Poly6Kernel p(h);
    ViscosityKernel v(h);
    for (const Vec3& x : samplePoints()) {
        const Real lp = fdLaplacian([&](const Vec3& y) { return p.W(y.squaredNorm()); }, x);
        const Real lv = fdLaplacian([&](const Vec3& y) { return v.W(y.norm()); }, x);
        EXPECT_NEAR(p.laplacian(x.squaredNorm()), lp, 1e-3 * std::abs(lp) + 1.0);
        EXPECT_NEAR(v.laplacian(x.norm()), lv, 1e-3 * std::abs(lv) + 1.0);
    }
}

// The DFSPH density pass's float pair (W, (dW/dr)/r) against the double kernel it
// replaces, across the support (both pieces, q = 1/2, r = 0, beyond h).
TEST(FluidKernels, FloatPairKernelMatchesCubicSpline) {
    CubicSplineKernel c(h);
    for (int k = 0; k <= 1200; ++k) {
        const Real r = h * k / 1000.0;
        float w, dwr;
        splineWdWr(splineConstants(c), float(r * r), w, dwr);
        ASSERT_TRUE(std::isfinite(w) && std::isfinite(dwr)) << "r/h = " << r / h;
        EXPECT_NEAR(w, c.W(r), 2e-6 * c.W(0)) << "r/h = " << r / h;
        // (dW/dr)/r, its limit l (-2) / h^2 at r = 0.
        const Real ref = r > 0 ? c.dW(r) / r : -2 * c.l / (h * h);
        EXPECT_NEAR(dwr, ref, 2e-6 * 2 * c.l / (h * h)) << "r/h = " << r / h;
        if (r >= h) {
            EXPECT_EQ(w, 0);
            EXPECT_EQ(dwr, 0);
        }
    }
}

TEST(FluidKernels, CoincidentPointsHaveZeroGradient) {
    SpikyKernel s(h);
    CubicSplineKernel c(h);
    EXPECT_TRUE(s.grad(Vec3::Zero(), 0).isZero());
    EXPECT_TRUE(c.grad(Vec3::Zero(), 0).isZero());
}

// The fluid's neighbour search (spatial::HierarchicalHash) on a fluid-like cloud.
TEST(FluidNeighbourSearch, HierarchicalHashMatchesBruteForce) {
    Rng rng(11);
    Vec3Array pts;
    for (int i = 0; i < 3000; ++i)
        pts.push_back(rng.uniformVec(Vec3(-0.3, -0.2, 0), Vec3(0.3, 0.4, 0.25)));
    pts.push_back(pts[5]);  // a coincident pair
    const Real r = 0.04;
    spatial::HierarchicalHash grid;
    spatial::NeighbourLists nl;
    grid.build(pts, r, nl);
    ASSERT_EQ(nl.count(), Index(pts.size()));
    for (Index i = 0; i < nl.count(); ++i) {
        std::vector<Index> got(nl.indices.begin() + nl.begin(i), nl.indices.begin() + nl.end(i));
        std::vector<Index> want;
        for (Index j = 0; j < Index(pts.size()); ++j)
            if ((pts[i] - pts[j]).squaredNorm() <= r * r) want.push_back(j);
        std::sort(got.begin(), got.end());
        ASSERT_EQ(got, want) << "particle " << i;
    }
    // The spatial order is a permutation.
    std::vector<Index> ord = grid.order();
    std::sort(ord.begin(), ord.end());
    for (Index k = 0; k < Index(ord.size()); ++k) ASSERT_EQ(ord[k], k);
}
