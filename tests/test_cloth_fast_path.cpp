// The double-buffered explicit step (Integrator::stepInto, used by Cloth::step), the
// branch-free spring pass with its careful fallback, and the skipped external buffer:
// each must give bitwise the results of the plain paths and keep Cloth::step's guarantees.
#include <gtest/gtest.h>
#include <omp.h>

#include <random>

#include "cloth/cloth.h"
#include "cloth/explicit_integrators.h"
#include "cloth/springs.h"

using namespace tomato;
using namespace tomato::cloth;

namespace {

const Vec3 kGravity(0, -9.81, 0);

struct Sheet {
    explicit Sheet(int n, bool collapse = false) {
        mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
        const auto c = gridCorners(n, n);
        std::vector<char> pins(n * n, 0);
        pins[c[0]] = pins[c[1]] = 1;
        mat.air_friction = 0.01;
        mat.wind = Vec3(0.5, 0, 0);
        forces = std::make_unique<ForceModel>(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass),
                                              pins, mat);
        forces->setGravity(kGravity);
        state.x = mesh.rest;
        state.v.assign(n * n, Vec3::Zero());
        for (Index i = 0; i < n * n; ++i)
            state.v[i] = Vec3(0.01 * (i % 7), -0.02 * (i % 5), 0.03 * (i % 3));
        if (collapse) state.x[n + 1] = state.x[n + 2];  // a structural spring with l = 0, L > 0
    }
    ClothMesh mesh;
    Material mat;
    std::unique_ptr<ForceModel> forces;
    ClothState state;
};

}  // namespace

TEST(DoubleBufferedStep, GivesBitwiseTheStateOfStepAndLeavesTheInputAlone) {
    for (Real lambda : {0.0, 1.0})
        for (bool collapse : {false, true})
            for (bool external : {false, true}) {
                Sheet s(12, collapse);
                if (external) s.forces->externalForces()[30] = Vec3(0, 0, 3);
                auto a = makeExplicitIntegrator(IntegratorKind::SymplecticEuler, *s.forces, lambda);
                auto b = makeExplicitIntegrator(IntegratorKind::SymplecticEuler, *s.forces, lambda);
                ClothState plain = s.state, in = s.state, out = s.state;
                for (int k = 0; k < 3; ++k) {
                    a->step(plain, *s.forces, 1e-4);
                    const ClothState before = in;
                    StepSums sums;
                    ASSERT_TRUE(b->stepInto(in, out, *s.forces, 1e-4, sums));
                    EXPECT_EQ(in.x, before.x);
                    EXPECT_EQ(in.v, before.v);
                    ASSERT_EQ(out.x, plain.x) << "lambda " << lambda << " collapse " << collapse;
                    ASSERT_EQ(out.v, plain.v);
                    EXPECT_TRUE(std::isfinite(sums.finite));
                    // The sums are those of the state change.
                    Real kinetic0 = 0, kinetic1 = 0;
                    for (Index i = 0; i < s.forces->vertexCount(); ++i) {
                        kinetic0 += s.forces->masses()[i] * before.v[i].squaredNorm();
                        kinetic1 += s.forces->masses()[i] * out.v[i].squaredNorm();
                    }
                    EXPECT_NEAR(sums.kinetic0, kinetic0, 1e-12 * kinetic0);
                    EXPECT_NEAR(sums.kinetic1, kinetic1, 1e-12 * kinetic1);
                    std::swap(in, out);
                }
            }
}

TEST(DoubleBufferedStep, NonFiniteStateMakesTheFiniteSumNonFinite) {
    Sheet s(8);
    auto integ = makeExplicitIntegrator(IntegratorKind::SymplecticEuler, *s.forces, 0);
    ClothState out = s.state;
    s.state.v[20] = Vec3(std::numeric_limits<Real>::infinity(), 0, 0);
    StepSums sums;
    ASSERT_TRUE(integ->stepInto(s.state, out, *s.forces, 1e-4, sums));
    EXPECT_FALSE(std::isfinite(sums.finite));
}

TEST(DoubleBufferedStep, RejectedStepRestoresTheStateExactly) {
    for (Real lambda : {0.0, 1.0}) {
        const auto c = gridCorners(10, 10);
        IntegratorSettings s;
        s.filter = lambda;
        Cloth cloth(makeGrid(10, 10, 1, 1, Vec3::Zero()), Material{}, {c[0], c[1]}, s);
        for (int k = 0; k < 5; ++k) ASSERT_TRUE(cloth.step(1e-4, kGravity));
        const Real dt = 20 * cloth.predictedMaxDt();
        bool rejected = false;
        for (int k = 0; k < 300 && !rejected; ++k) {
            const Vec3Array x = cloth.positions(), v = cloth.velocities();
            if (!cloth.step(dt, kGravity)) {
                rejected = true;
                EXPECT_EQ(cloth.positions(), x);  // bitwise: no copy-back involved
                EXPECT_EQ(cloth.velocities(), v);
            }
        }
        EXPECT_TRUE(rejected) << "lambda " << lambda;
        EXPECT_TRUE(cloth.step(1e-4, kGravity));  // and the cloth goes on from there
    }
}

TEST(DoubleBufferedStep, SameTrajectoryAsTheCopyingPathOfOtherIntegrators) {
    // Forward Euler has no double-buffered path: Cloth::step copies and checks as before.
    // Symplectic Euler through Cloth::step equals the bare integrator step by step.
    const auto c = gridCorners(9, 9);
    IntegratorSettings s;
    Cloth cloth(makeGrid(9, 9, 1, 1, Vec3::Zero()), Material{}, {c[0], c[1]}, s);
    Sheet ref(9);
    ref.forces = std::make_unique<ForceModel>(
        buildSprings(ref.mesh, Material{}), lumpedMasses(ref.mesh, 0.2),
        [&] {
            std::vector<char> p(81, 0);
            p[c[0]] = p[c[1]] = 1;
            return p;
        }(),
        Material{});
    ref.forces->setGravity(kGravity);
    ref.state.v.assign(81, Vec3::Zero());
    auto integ = makeExplicitIntegrator(IntegratorKind::SymplecticEuler, *ref.forces, 0);
    for (int k = 0; k < 20; ++k) {
        ASSERT_TRUE(cloth.step(2e-4, kGravity));
        integ->step(ref.state, *ref.forces, 2e-4);
        ASSERT_EQ(cloth.positions(), ref.state.x);
        ASSERT_EQ(cloth.velocities(), ref.state.v);
    }
}

TEST(SpringPass, CollapsedSpringFallbackEqualsTheGatherPath) {
    // One thread: the branch-free pass sees l = 0 and redoes the careful pass; two
    // threads: the per-spring gather. Same forces, bitwise.
    Sheet s(8, true);
    s.state.x[5] = s.state.x[6];
    const int saved = omp_get_max_threads();
    Vec3Array one, two;
    omp_set_num_threads(1);
    s.forces->computeForces(s.state.x, s.state.v, one);
    omp_set_num_threads(2);
    s.forces->computeForces(s.state.x, s.state.v, two);
    omp_set_num_threads(saved);
    for (const Vec3& f : one) EXPECT_TRUE(f.allFinite());
    EXPECT_EQ(one, two);
}

TEST(ExternalForces, SkippedUntilTouchedThenApplied) {
    Sheet s(6);
    EXPECT_FALSE(s.forces->externalForcesUsed());
    Vec3Array f0, f1;
    s.forces->computeForces(s.state.x, s.state.v, f0);
    s.forces->externalForces()[10] = Vec3(1, 2, 3);
    EXPECT_TRUE(s.forces->externalForcesUsed());
    s.forces->computeForces(s.state.x, s.state.v, f1);
    for (Index i = 0; i < s.forces->vertexCount(); ++i)
        EXPECT_LT((f1[i] - f0[i] - (i == 10 ? Vec3(1, 2, 3) : Vec3::Zero())).norm(), 1e-12) << i;
}

TEST(DoubleBufferedStep, FilteredStepEqualsTheBareStepAndKeepsMomentum) {
    // The filter is fused into the update loop (velocity_filter.h): Cloth::step's
    // double-buffered path and the bare integrator step give the same bits, and with no
    // pins and no gravity the filtered step keeps the linear momentum (springs and the
    // filter's exchanges only move momentum between vertices).
    for (bool pinned : {true, false}) {
        const auto c = gridCorners(9, 9);
        IntegratorSettings s;
        s.filter = 1.0;
        s.filter_form = FilterForm::Thesis;  // as makeExplicitIntegrator's bare step below
        std::vector<Index> pins;
        if (pinned) pins = {c[0], c[1]};
        const Vec3 gravity = pinned ? kGravity : Vec3::Zero();
        Cloth cloth(makeGrid(9, 9, 1, 1, Vec3::Zero()), Material{}, pins, s);
        Sheet ref(9);
        std::vector<char> p(81, 0);
        for (Index q : pins) p[q] = 1;
        ref.forces = std::make_unique<ForceModel>(buildSprings(ref.mesh, Material{}),
                                                  lumpedMasses(ref.mesh, 0.2), p, Material{});
        ref.forces->setGravity(gravity);
        std::mt19937 rng(3);
        std::uniform_real_distribution<Real> u(-0.1, 0.1);
        ref.state.v.assign(81, Vec3::Zero());
        for (Vec3& q : ref.state.v) q = Vec3(u(rng), u(rng), u(rng));
        for (Index q : pins) ref.state.v[q] = Vec3::Zero();
        ref.state.x = ref.mesh.rest;
        for (Vec3& q : ref.state.x)
            q += Vec3(u(rng), u(rng), u(rng)) * 0.05 / 8;  // springs stretched
        for (Index q : pins) ref.state.x[q] = ref.mesh.rest[q];
        Cloth::State start = cloth.saveState();
        start.x = ref.state.x, start.v = ref.state.v;
        cloth.restoreState(start);
        auto integ = makeExplicitIntegrator(IntegratorKind::SymplecticEuler, *ref.forces, 1.0);
        const auto momentum = [&](const Vec3Array& v) {
            Vec3 m = Vec3::Zero();
            for (Index i = 0; i < 81; ++i) m += ref.forces->masses()[i] * v[i];
            return m;
        };
        const Vec3 p0 = momentum(ref.state.v);
        for (int k = 0; k < 20; ++k) {
            ASSERT_TRUE(cloth.step(2e-4, gravity));
            integ->step(ref.state, *ref.forces, 2e-4);
            ASSERT_EQ(cloth.positions(), ref.state.x);
            ASSERT_EQ(cloth.velocities(), ref.state.v);
            if (!pinned) {
                EXPECT_LT((momentum(ref.state.v) - p0).norm(), 1e-12) << k;
            }
        }
    }
}
