// An elongated drop without gravity oscillates under surface tension (thesis fig.
// 3.12): the surface force (Akinci 2013 cohesion + curvature) pulls the 2:1:1 block
// towards a sphere, it overshoots into an oblate shape and rings; viscosity damps it. Checks that
// the x/y aspect ratio (from second moments) crosses 1 at least twice, that the oscillation decays
// and that the drop stays together (bounded, no particle flies off).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fluid/fluid.h"

using namespace tomato;
using namespace tomato::fluid;

namespace {

struct Shape {
    Real aspect;        // sqrt(<dx^2> / <dy^2>)
    Real max_distance;  // from the centre of mass
};

Shape shapeOf(const Fluid& f) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& x : f.positions()) c += x;
    c /= Real(f.particleCount());
    Real xx = 0, yy = 0, far = 0;
    for (const Vec3& x : f.positions()) {
        const Vec3 d = x - c;
        xx += d.x() * d.x(), yy += d.y() * d.y();
        far = std::max(far, d.norm());
    }
    return {std::sqrt(xx / yy), far};
}

}  // namespace

TEST(FluidDrop, OscillatesUnderSurfaceTension) {
    FluidSettings s;
    s.name = "drop";
    s.solver = SolverKind::SPH;
    s.radius = 0.02;
    // Sound speed 3.2 m/s, ~10x the flow. Stiffer (25) was measured to keep the drop
    // buzzing at 0.3 m/s rms against the cohesion; at 10 it rings down.
    s.stiffness = 10;
    s.viscosity = 0.3;
    s.surface_tension = 1;
    s.dt = 0.0016;
    EmitterSettings e;
    e.min = Vec3(-0.06, -0.03, -0.03), e.max = Vec3(0.06, 0.03, 0.03), e.spacing = 0.01;
    Fluid f(s, {e}, {});
    const Shape start = shapeOf(f);
    ASSERT_GT(start.aspect, 1.8);
    const Vec3 p0 = f.momentum();
    std::vector<Real> swings = {start.aspect - 1};  // largest |aspect - 1| per half period
    int side = 1;                                   // aspect above 1
    Real far = 0;
    for (int frame = 0; frame < 60; ++frame) {
        f.advance(1.0 / 60, Vec3::Zero(), frame / 60.0);
        const Shape sh = shapeOf(f);
        far = std::max(far, sh.max_distance);
        // Hysteresis so noise around 1 is not counted as a crossing.
        if ((side > 0 && sh.aspect < 0.97) || (side < 0 && sh.aspect > 1.03))
            side = -side, swings.push_back(0);
        swings.back() = std::max(swings.back(), std::abs(sh.aspect - 1));
    }
    const int crossings = int(swings.size()) - 1;
    EXPECT_GE(crossings, 3);  // measured: 4 in 1 s (period ~0.5 s)
    ASSERT_GE(crossings, 2);
    EXPECT_GT(swings[1], 0.15);  // a real overshoot into the oblate shape
    for (std::size_t k = 2; k < swings.size() - 1; ++k)
        EXPECT_LT(swings[k], swings[k - 2]) << "half period " << k;
    // Together: no particle further out than the initial half-diagonal plus a spacing.
    EXPECT_LT(far, start.max_distance + 0.01);
    // Cohesion and curvature forces are pairwise equal and opposite.
    EXPECT_LT((f.momentum() - p0).norm(), 1e-9 * f.mass());
}
