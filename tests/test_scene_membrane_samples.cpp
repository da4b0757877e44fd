// The membrane in the fluid's pressure (scene/membrane_samples.h, docs/fluid.md "Moving
// samples"): the samples' layout on a cloth, the impulses going back to its vertices,
// and water resting on a rigidly pinned sheet carried by the samples' pressure: the
// vertical force on the sheet is the water's weight, and the resting particles no longer
// hop as they do when only the contacts hold them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene/membrane_samples.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato {
namespace {

TEST(MembraneSamples, CoverTheTriangleAboutASpacingApartWithoutDuplicates) {
    // A unit square of two triangles, spacing 0.1: an 11 x 11 grid over both legs of
    // each triangle, plus the inner points of the shared diagonal cut in 15 (the longest
    // edge's own samples), each sampled once though both triangles put it there (those
    // within a quarter spacing of a grid point merge with it).
    const Vec3Array x = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}};
    const std::vector<std::array<Index, 3>> tris = {{0, 1, 2}, {0, 2, 3}};
    const MembraneSamples m(x, tris, 0.1);
    EXPECT_GE(m.size(), 121 + 10);
    EXPECT_LE(m.size(), 121 + 14);
    Vec3Array p;
    m.appendPositions(x, p);
    ASSERT_EQ(Index(p.size()), m.size());
    Real nearest_max = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_NEAR(p[i].y(), 0, 1e-15);
        Real nearest = 1e9;
        for (std::size_t j = 0; j < p.size(); ++j)
            if (j != i) nearest = std::min(nearest, (p[i] - p[j]).norm());
        EXPECT_GT(nearest, 0.04) << "duplicate sample " << i;
        nearest_max = std::max(nearest_max, nearest);
    }
    EXPECT_LE(nearest_max, 0.1 + 1e-12);
    // Moved rigidly by d over h, every sample moves with velocity d / h.
    Vec3Array x1 = x;
    const Vec3 d(0.01, -0.02, 0.03);
    for (Vec3& v : x1) v += d;
    Vec3Array vel;
    m.appendVelocities(x, x1, 0.5, vel);
    for (const Vec3& v : vel) EXPECT_NEAR((v - d / 0.5).norm(), 0, 1e-12);
}

TEST(MembraneSamples, ImpulsesGoBackToTheVerticesWithTheirMomentumAndMoment) {
    const Vec3Array x = {{0, 0, 0}, {1, 0, 0}, {0.2, 0.1, 1}, {-0.5, 0, 0.7}};
    const std::vector<std::array<Index, 3>> tris = {{0, 1, 2}, {0, 2, 3}};
    const MembraneSamples m(x, tris, 0.07);
    Vec3Array p;
    m.appendPositions(x, p);
    Vec3Array j(p.size() + 3, Vec3::Zero());  // three leading entries not this cloth's
    Vec3 total = Vec3::Zero(), moment = Vec3::Zero();
    for (std::size_t k = 0; k < p.size(); ++k) {
        j[k + 3] = Vec3(std::sin(1.0 * k), -1 - std::cos(0.3 * k), 0.5 * std::sin(2.0 * k));
        total += j[k + 3];
        moment += p[k].cross(j[k + 3]);
    }
    Vec3Array vertex(x.size(), Vec3::Zero());
    m.spreadImpulses(j, 3, vertex);
    Vec3 vtotal = Vec3::Zero(), vmoment = Vec3::Zero();
    for (std::size_t i = 0; i < x.size(); ++i)
        vtotal += vertex[i], vmoment += x[i].cross(vertex[i]);
    EXPECT_NEAR((vtotal - total).norm(), 0, 1e-10 * total.norm());
    // Barycentric weights keep the moment too (a force at a point of a triangle is
    // equivalent to its shares at the corners, for a rigid triangle).
    EXPECT_NEAR((vmoment - moment).norm(), 0, 1e-10 * total.norm());
}

// Water in a square box tank whose floor is a sheet pinned at every vertex (fixed
// geometry): the tank's analytic walls hold it sideways, the sheet carries it.
SceneDesc poolOnRigidSheet(bool samples) {
    SceneDesc s = parseSceneString(
        "scene \"pool\" {\n  duration 3 fps 20 gravity 0 -9.81 0\n"
        "  cloth \"sheet\" { grid 13 13 size 0.24 0.24 center 0 0.3 0 mass 0.1 stretch 400 "
        "shear 40 bend 2 damping projected 0.05 pin corners integrator symplectic_euler dt "
        "0.001 }\n"
        "  fluid \"w\" { block min -0.085 0.312 -0.085 max 0.085 0.36 0.085 spacing 0.01\n"
        "    solver dfsph rest_density 1000 viscosity 0.2 radius 0.02 xsph 0.05 dt 0.002 }\n"
        "  obstacle \"tank\" { box min -0.1 0 -0.1 max 0.1 0.6 0.1 inside }\n}\n");
    ClothDesc& c = s.cloths[0];
    c.pin_mode = PinMode::Indices;
    c.pins.clear();
    for (int i = 0; i < c.grid_nx * c.grid_ny; ++i) c.pins.push_back(i);
    c.fluid_samples = samples;
    return s;
}

struct PoolAtRest {
    Real carried = 0, pressure_share = 0, weight = 0, vy_rms = 0;
    long long contacts = 0, leaks = 0;
    Index samples = 0;
};

PoolAtRest settle(bool samples) {
    World w(poolOnRigidSheet(samples));
    const fluid::Fluid& f = *w.fluids()[0].fluid;
    PoolAtRest r;
    for (int k = 0; k < 24; ++k) r.leaks += *w.advanceFrame().leaks;  // 1.2 s to settle
    ContactStage& stage = const_cast<ContactStage&>(*w.contactStage());
    r.samples = stage.sampleCount(0);
    Real seconds = 0;
    stage.takeClothImpulse(seconds);
    stage.takePressureImpulse();
    Real vy2 = 0;
    long long n = 0;
    for (int k = 0; k < 10; ++k) {  // 0.5 s at rest
        const FrameRecord rec = w.advanceFrame();
        r.leaks += *rec.leaks, r.contacts += *rec.contacts;
        for (const Vec3& v : f.velocities()) vy2 += v.y() * v.y(), ++n;
    }
    const Vec3 impulse = stage.takeClothImpulse(seconds);
    const Vec3 pressure = stage.takePressureImpulse();
    EXPECT_NEAR(seconds, 0.5, 1e-9);
    r.carried = -impulse.y() / seconds;
    r.pressure_share = impulse.y() != 0 ? pressure.y() / impulse.y() : 0;
    r.weight = f.mass() * 9.81;
    r.vy_rms = std::sqrt(vy2 / Real(n));
    // Nothing fell through the sheet.
    for (const Vec3& x : f.positions()) EXPECT_GT(x.y(), 0.3);
    return r;
}

TEST(MembraneSamples, WaterOnARigidlyPinnedSheetIsCarriedByItsPressureWithoutHopping) {
    const PoolAtRest with = settle(true);
    const PoolAtRest without = settle(false);
    std::printf(
        "samples %lld: carried %.4f N of %.4f N (pressure %.1f %%), vy rms %.4f m/s, "
        "contacts at rest %lld\n"
        "contacts only: carried %.4f N of %.4f N, vy rms %.4f m/s, contacts at rest %lld\n",
        (long long)with.samples, with.carried, with.weight, 100 * with.pressure_share, with.vy_rms,
        with.contacts, without.carried, without.weight, without.vy_rms, without.contacts);
    EXPECT_GT(with.samples, 500);
    EXPECT_EQ(without.samples, 0);
    EXPECT_EQ(with.leaks, 0);
    EXPECT_EQ(without.leaks, 0);
    // The sheet carries the water's weight, through the samples' pressure.
    EXPECT_NEAR(with.carried, with.weight, 0.05 * with.weight);
    EXPECT_GT(with.pressure_share, 0.95);
    // The resting layer no longer hops off the contacts: far quieter than without.
    EXPECT_LT(with.vy_rms, 0.5 * without.vy_rms);
}

}  // namespace
}  // namespace tomato
