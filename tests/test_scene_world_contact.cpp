// The World's contact stage (scene/contact_stage.h, docs/contact.md): momentum passed
// between particles and a free cloth, resting contact that never freezes the run, a pour
// on a pinned handkerchief with no leak at its dt and at 4x it, the cloth sagging under
// the water, the same result for 1 and 2 threads, and the stages only where they ran.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene/scene_parser.h"
#include "scene/world.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace tomato {
namespace {

const std::string kPour = std::string(TOMATO_SOURCE_DIR) + "/tests/data/scenes/pour_short.tomato";

Vec3 clothMomentum(const World& w) {
    Vec3 p = Vec3::Zero();
    for (const ClothObject& c : w.cloths()) {
        const auto& m = c.cloth().forceModel().masses();
        for (Index i = 0; i < c.cloth().vertexCount(); ++i)
            p += m[std::size_t(i)] * c.cloth().velocities()[std::size_t(i)];
    }
    return p;
}

TEST(WorldContact, ParticlesHittingAFreeClothKeepTheTotalMomentum) {
    // No gravity, a free sheet at rest, a small block of water flying up into it: the
    // momentum of water, sheet and the impulses not yet passed on stays what it was,
    // through the contacts alone and with the sheet's samples in the fluid's pressure.
    for (bool samples : {false, true}) {
        SCOPED_TRACE(samples);
        SceneDesc scene = parseSceneString(
            "scene \"m\" {\n  duration 0.2 fps 50 gravity 0 0 0\n"
            "  cloth \"sheet\" { grid 6 6 size 0.3 0.3 center 0 0.5 0 mass 0.05 stretch 200 "
            "shear 20 bend 1 damping projected 0.01 pin none integrator symplectic_euler dt "
            "0.0005 }\n"
            "  fluid \"w\" { block min -0.03 0.4 -0.03 max 0.03 0.42 0.03 spacing 0.02 velocity 0 "
            "2 0\n    solver sph rest_density 1000 stiffness 100 viscosity 0 radius 0.04 dt 0.002 "
            "}\n}\n");
        scene.cloths[0].fluid_samples = samples;
        World w(scene);
        ASSERT_NE(w.contactStage(), nullptr);
        const Vec3 before = w.fluids()[0].fluid->momentum() + clothMomentum(w);
        ASSERT_GT(before.norm(), 0);
        long long contacts = 0;
        for (int f = 0; f < 4; ++f) {
            const FrameRecord r = w.advanceFrame();
            contacts += *r.contacts;
            EXPECT_EQ(*r.leaks, 0);
        }
        if (!samples) {
            EXPECT_GT(contacts, 0);  // with samples the pressure stops the block
        }
        Vec3 pending = w.contactStage()->pendingPressureImpulse();
        for (const Vec3Array& imp : w.contactStage()->clothImpulses())
            for (const Vec3& i : imp) pending += i;
        const Vec3 after = w.fluids()[0].fluid->momentum() + clothMomentum(w) + pending;
        EXPECT_NEAR((after - before).norm(), 0, 1e-9 * before.norm());
        // The sheet was pushed up.
        EXPECT_GT(clothMomentum(w).y(), 0.1 * before.y());
    }
}

TEST(WorldContact, ParticlesRestingOnAClothKeepTheRunAdvancing) {
    // The contacts alone hold the water (the samples would keep it off the sheet).
    SceneDesc scene = parseSceneString(
        "scene \"r\" {\n  duration 1 fps 10 gravity 0 -9.81 0\n"
        "  cloth \"sheet\" { grid 5 5 size 0.3 0.3 center 0 0.5 0 mass 0.1 stretch 500 "
        "shear 50 bend 1 damping projected 0.05 pin corners integrator symplectic_euler dt "
        "0.0005 }\n"
        "  fluid \"w\" { block min -0.02 0.501 -0.02 max 0.02 0.522 0.02 spacing 0.02\n"
        "    solver sph rest_density 1000 stiffness 100 viscosity 0.1 radius 0.04 dt 0.004 }\n"
        "}\n");
    scene.cloths[0].fluid_samples = false;
    World w(scene);
    for (int f = 1; f <= 6; ++f) {
        const FrameRecord r = w.advanceFrame();
        EXPECT_NEAR(r.time, 0.1 * f, 1e-12);
        EXPECT_EQ(r.coupling_steps, 25);  // 0.1 s / 0.004 s: never a smaller step
        if (f > 1) {
            EXPECT_GT(*r.contacts, 0);  // the sheet sags away first
        }
        EXPECT_EQ(*r.leaks, 0);
    }
    // Still on the cloth's upper side: above the lowest vertex of the sagging sheet.
    Real lowest = 1e9;
    for (const Vec3& x : w.cloths()[0].cloth().positions()) lowest = std::min(lowest, x.y());
    for (const Vec3& x : w.fluids()[0].fluid->positions()) EXPECT_GT(x.y(), lowest);
}

SceneDesc pourScene(Real fluid_dt_factor) {
    SceneDesc s = parseSceneFile(kPour);
    s.fluids[0].settings.dt *= fluid_dt_factor;
    return s;
}

struct PourResult {
    long long contacts = 0, leaks = 0;
    Real centre_y = 0;
    Vec3Array particles, cloth;
    std::vector<std::array<Index, 3>> triangles;
};

// The height of the cloth under (or over) p: the triangle whose projection on the
// horizontal plane holds p, interpolated; NaN outside the cloth.
Real clothHeightUnder(const Vec3Array& x, const std::vector<std::array<Index, 3>>& tris,
                      const Vec3& p) {
    for (const auto& t : tris) {
        const Vec3 &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
        const Real d = (b.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (b.z() - a.z());
        if (d == 0) continue;
        const Real v = ((p.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (p.z() - a.z())) / d;
        const Real w = ((b.x() - a.x()) * (p.z() - a.z()) - (p.x() - a.x()) * (b.z() - a.z())) / d;
        if (v >= 0 && w >= 0 && v + w <= 1)
            return a.y() + v * (b.y() - a.y()) + w * (c.y() - a.y());
    }
    return std::nan("");
}

PourResult runPour(const SceneDesc& s, int frames) {
    World w(s);
    PourResult r;
    for (int f = 0; f < frames; ++f) {
        const FrameRecord rec = w.advanceFrame();
        if (rec.contacts) r.contacts += *rec.contacts, r.leaks += *rec.leaks;
    }
    const Vec3Array& x = w.cloths()[0].cloth().positions();
    r.centre_y = x[x.size() / 2].y();
    r.cloth = x;
    r.triangles = w.cloths()[0].cloth().triangles();
    if (!w.fluids().empty()) r.particles = w.fluids()[0].fluid->positions();
    return r;
}

TEST(WorldContact, PourOnThePinnedHandkerchiefLeaksNothingAtDtAndFourTimesDtAndSags) {
    SceneDesc dry = pourScene(1);
    dry.fluids.clear();
    const PourResult without = runPour(dry, 8);
    for (Real factor : {1.0, 4.0}) {
        SCOPED_TRACE(factor);
        const PourResult r = runPour(pourScene(factor), 8);
        // The cloth's samples hold the liquid by its pressure, the contacts are what
        // the CCD still had to stop (few or none).
        std::printf("dt x %g: %lld contacts, %lld leaks\n", factor, r.contacts, r.leaks);
        EXPECT_EQ(r.leaks, 0);
        // The water weighs the cloth down below where it hangs alone.
        EXPECT_LT(r.centre_y, without.centre_y - 0.005);
        // And the water over the cloth is on its upper side (some splashes over the edge).
        int over = 0;
        for (const Vec3& p : r.particles) {
            const Real y = clothHeightUnder(r.cloth, r.triangles, p);
            if (std::isnan(y)) continue;
            ++over;
            EXPECT_GT(p.y(), y);
        }
        EXPECT_GT(over, 100);
    }
}

TEST(WorldContact, OneAndTwoThreadsGiveTheSameResult) {
#ifdef _OPENMP
    omp_set_num_threads(1);
    const PourResult one = runPour(pourScene(1), 4);
    omp_set_num_threads(2);
    const PourResult two = runPour(pourScene(1), 4);
    EXPECT_EQ(one.contacts, two.contacts);
    ASSERT_EQ(one.particles.size(), two.particles.size());
    for (std::size_t i = 0; i < one.particles.size(); ++i)
        EXPECT_EQ(one.particles[i], two.particles[i]) << i;
    for (std::size_t i = 0; i < one.cloth.size(); ++i) EXPECT_EQ(one.cloth[i], two.cloth[i]) << i;
#else
    GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(WorldContact, WaterRestingInAPinnedSheetIsCarriedByIt) {
    // A small pool settles in a sheet pinned at its corners; then, over half a second at
    // rest, the force passed to the sheet (its samples' pressure and the contacts) is
    // the water's weight.
    World w(parseSceneString(
        "scene \"pool\" {\n  duration 3 fps 20 gravity 0 -9.81 0\n"
        "  cloth \"sheet\" { grid 12 12 size 0.3 0.3 center 0 0.5 0 mass 0.1 stretch 400 "
        "shear 40 bend 2 damping projected 0.05 pin corners integrator symplectic_euler dt "
        "0.0005 }\n"
        "  fluid \"w\" { block min -0.04 0.51 -0.04 max 0.04 0.55 0.04 spacing 0.01\n"
        "    solver dfsph rest_density 1000 viscosity 0.2 radius 0.02 dt 0.002 }\n}\n"));
    const fluid::Fluid& f = *w.fluids()[0].fluid;
    for (int k = 0; k < 30; ++k) EXPECT_EQ(*w.advanceFrame().leaks, 0);  // 1.5 s to settle
    Real seconds = 0;
    ContactStage& stage = const_cast<ContactStage&>(*w.contactStage());
    stage.takeClothImpulse(seconds);
    Vec3 com0 = Vec3::Zero();
    for (const Vec3& x : f.positions()) com0 += x / Real(f.particleCount());
    for (int k = 0; k < 10; ++k) EXPECT_EQ(*w.advanceFrame().leaks, 0);
    const Vec3 impulse = stage.takeClothImpulse(seconds);
    EXPECT_NEAR(seconds, 0.5, 1e-9);
    // All the water is in the sheet (none spilled) and at rest: its centre of mass
    // stays put over the window.
    Real lowest = 1e9;
    for (const Vec3& x : w.cloths()[0].cloth().positions()) lowest = std::min(lowest, x.y());
    Vec3 com1 = Vec3::Zero();
    for (const Vec3& x : f.positions()) {
        ASSERT_GT(x.y(), lowest);
        com1 += x / Real(f.particleCount());
    }
    EXPECT_LT((com1 - com0).norm(), 0.005);
    const Real weight = f.mass() * 9.81;
    std::printf("carried %.4f N, weight %.4f N, centre of mass moved %.2g m\n",
                -impulse.y() / seconds, weight, (com1 - com0).norm());
    EXPECT_NEAR(-impulse.y() / seconds, weight, 0.05 * weight);
}

TEST(WorldContact, StagesOnlyWhereSomethingCollides) {
    // A fluid with only a plane (no triangles): no contact stage, no counts.
    World plane(parseSceneString(
        "scene \"p\" {\n  duration 0.1 fps 30\n"
        "  fluid \"w\" { block min 0 0.1 0 max 0.04 0.14 0.04 spacing 0.02 solver sph radius "
        "0.04 dt 0.002 }\n"
        "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 }\n}\n"));
    EXPECT_EQ(plane.contactStage(), nullptr);
    const FrameRecord r = plane.advanceFrame();
    EXPECT_FALSE(r.contacts.has_value());
    for (const char* absent : {"broad_phase", "contact"}) EXPECT_FALSE(plane.stages().has(absent));
    // Fluid and cloth: both stages, and the counts in every frame.
    World pour(pourScene(1));
    const FrameRecord p = pour.advanceFrame();
    ASSERT_TRUE(p.contacts.has_value());
    ASSERT_TRUE(p.leaks.has_value());
    for (const char* present : {"broad_phase", "contact"}) EXPECT_TRUE(pour.stages().has(present));
}

}  // namespace
}  // namespace tomato
