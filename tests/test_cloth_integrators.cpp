// Integrators against analytic solutions (thesis ch. 2 and 4): the single spring
// oscillator, y' = -10 y (fig. 2.2), CG against CHOLMOD, pins, energy conservation.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "cloth/cloth.h"
#include "cloth/explicit_integrators.h"
#include "cloth/implicit_integrators.h"
#include "cloth/integrator.h"
#include "cloth/stability.h"

using namespace tomato;
using namespace tomato::cloth;

namespace {

// Vertex 0 pinned at the origin, vertex 1 (mass m) on a spring k, rest L, displaced by A
// along x: x(t) = L + A cos(w t), w = sqrt(k / m). The spring is linear along its axis.
struct Oscillator {
    Real k = 100, m = 1, L = 1, A = 0.1;
    Real w() const { return std::sqrt(k / m); }
    ForceModel forces() const {
        Material mat;
        mat.damping_model = DampingModel::None;
        return ForceModel({Spring{0, 1, L, k, SpringKind::Structural}}, {1.0, m}, {1, 0}, mat);
    }
    ClothState start() const {
        ClothState s;
        s.x = {Vec3::Zero(), Vec3(L + A, 0, 0)};
        s.v = {Vec3::Zero(), Vec3::Zero()};
        return s;
    }
    Real energy(const ClothState& s) const {
        const Real e = s.x[1].x() - L;
        return 0.5 * m * s.v[1].squaredNorm() + 0.5 * k * e * e;
    }
};

std::unique_ptr<Integrator> make(IntegratorKind kind, const ForceModel& f, Real lambda = 0) {
    if (isImplicit(kind)) return makeImplicitIntegrator(kind, f, makeCgSolver(1e-14, 100));
    return makeExplicitIntegrator(kind, f, lambda);
}

}  // namespace

TEST(Oscillator, ForwardEulerAmplitudeGrowsByItsKnownFactor) {
    Oscillator o;
    const ForceModel f = o.forces();
    auto integ = make(IntegratorKind::ForwardEuler, f);
    ClothState s = o.start();
    const Real h = 0.01, e0 = o.energy(s);
    for (int n = 0; n < 200; ++n) integ->step(s, f, h);
    // Forward Euler on an undamped oscillator: energy x (1 + h^2 w^2) every step (200
    // steps keep the amplitude below L, where the spring stays linear).
    EXPECT_NEAR(o.energy(s) / e0, std::pow(1 + h * h * o.w() * o.w(), 200),
                1e-9 * o.energy(s) / e0);
    EXPECT_GT(o.energy(s), 1.5 * e0);
}

TEST(Oscillator, SymplecticEulerKeepsBoundedEnergyAndTracksTheSolution) {
    Oscillator o;
    const ForceModel f = o.forces();
    auto integ = make(IntegratorKind::SymplecticEuler, f);
    ClothState s = o.start();
    const Real h = 0.005, e0 = o.energy(s);
    Real worst = 0;
    for (int n = 1; n <= 20000; ++n) {  // ~160 periods
        integ->step(s, f, h);
        worst = std::max(worst, std::abs(o.energy(s) / e0 - 1));
    }
    EXPECT_LT(worst, h * o.w());  // bounded, O(h w), no drift
    // One period later the phase error is small.
    ClothState p = o.start();
    const Real T = 2 * M_PI / o.w();
    const int steps = int(std::round(T / h));
    for (int n = 0; n < steps; ++n) integ->step(p, f, h);
    EXPECT_NEAR(p.x[1].x(), o.L + o.A * std::cos(o.w() * steps * h), 0.05 * o.A);
}

TEST(Oscillator, BackwardEulerDecaysByItsKnownFactor) {
    for (Real h : {0.01, 0.1, 1.0}) {
        Oscillator o;
        const ForceModel f = o.forces();
        auto integ = make(IntegratorKind::BackwardEuler, f);
        ClothState s = o.start();
        const Real e0 = o.energy(s);
        for (int n = 0; n < 50; ++n) integ->step(s, f, h);
        // (x, v) -> (I - hA)^-1 (x, v): energy / (1 + h^2 w^2) every step (the linearisation
        // is exact for this linear force).
        EXPECT_NEAR(o.energy(s) / e0, std::pow(1 + h * h * o.w() * o.w(), -50), 1e-8)
            << "h = " << h;
    }
}

TEST(Oscillator, SecondAndFourthOrderMethodsMatchTheAnalyticSolution) {
    struct Case {
        IntegratorKind kind;
        Real tolerance;  // |x - exact| after one period, relative to A
    };
    for (Case c : {Case{IntegratorKind::Verlet, 2e-3}, Case{IntegratorKind::RK4, 1e-6},
                   Case{IntegratorKind::BDF2, 3e-2}}) {
        Oscillator o;
        const ForceModel f = o.forces();
        auto integ = make(c.kind, f);
        ClothState s = o.start();
        const Real h = 0.002;
        const int steps = 314;  // about one period (T = 0.628 s)
        for (int n = 0; n < steps; ++n) integ->step(s, f, h);
        const Real exact = o.L + o.A * std::cos(o.w() * steps * h);
        EXPECT_NEAR(s.x[1].x(), exact, c.tolerance * o.A) << toString(c.kind);
    }
}

// The damped oscillator m x'' = -k x - d x' (point damping, eq. 9.9): x(t) = A e^(-c t)
// (cos(wd t) + (c / wd) sin(wd t)), c = d / 2m, wd = sqrt(w^2 - c^2). The damping force
// depends on the velocity, so the order of each method shows in its error over halvings.
TEST(DampedOscillator, EachMethodConvergesAtItsOrder) {
    struct Case {
        IntegratorKind kind;
        Real order;
    };
    const Real k = 100, m = 1, L = 1, A = 0.1, d = 2, t_end = 0.5;
    const Real c = d / (2 * m), wd = std::sqrt(k / m - c * c);
    const Real exact =
        L + A * std::exp(-c * t_end) * (std::cos(wd * t_end) + c / wd * std::sin(wd * t_end));
    Material mat;
    mat.damping_model = DampingModel::Point;
    mat.damping = d;
    const ForceModel f({Spring{0, 1, L, k, SpringKind::Structural}}, {1.0, m}, {1, 0}, mat);
    for (Case cs : {Case{IntegratorKind::SymplecticEuler, 1}, Case{IntegratorKind::Verlet, 2},
                    Case{IntegratorKind::RK4, 4}}) {
        Real err[3];
        for (int r = 0; r < 3; ++r) {
            const int steps = 250 << r;
            const Real h = t_end / steps;
            auto integ = make(cs.kind, f);
            ClothState s;
            s.x = {Vec3::Zero(), Vec3(L + A, 0, 0)};
            s.v = {Vec3::Zero(), Vec3::Zero()};
            for (int n = 0; n < steps; ++n) integ->step(s, f, h);
            err[r] = std::abs(s.x[1].x() - exact);
        }
        for (int r = 0; r < 2; ++r)
            EXPECT_NEAR(std::log2(err[r] / err[r + 1]), cs.order, 0.2)
                << toString(cs.kind) << " halving " << r;
    }
}

TEST(Oscillator, Bdf2IsSecondOrderAndDissipative) {
    Oscillator o;
    const ForceModel f = o.forces();
    Real err[2];
    for (int r = 0; r < 2; ++r) {
        const Real h = r == 0 ? 0.004 : 0.002;
        auto integ = make(IntegratorKind::BDF2, f);
        ClothState s = o.start();
        const int steps = int(std::round(0.4 / h));
        for (int n = 0; n < steps; ++n) integ->step(s, f, h);
        err[r] = std::abs(s.x[1].x() - (o.L + o.A * std::cos(o.w() * 0.4)));
    }
    EXPECT_GT(err[0] / err[1], 3.0);  // ~4 for second order (first step is backward Euler)
    auto integ = make(IntegratorKind::BDF2, f);
    ClothState s = o.start();
    for (int n = 0; n < 200; ++n) integ->step(s, f, 0.05);
    EXPECT_LT(o.energy(s), o.energy(o.start()));
}

// y' = -10 y as a point-damped particle: m v' = -d v with d / m = 10 (thesis fig. 2.2).
TEST(LinearDecay, ForwardAndBackwardEulerAtFigure22Steps) {
    Material mat;
    mat.damping_model = DampingModel::Point;
    mat.damping = 10;
    const ForceModel f({}, {1.0}, {}, mat);
    for (Real h : {0.1, 0.15, 0.2}) {
        for (IntegratorKind kind : {IntegratorKind::ForwardEuler, IntegratorKind::BackwardEuler}) {
            auto integ = make(kind, f);
            ClothState s;
            s.x = {Vec3::Zero()};
            s.v = {Vec3(1, 0, 0)};
            const Real factor =
                kind == IntegratorKind::ForwardEuler ? 1 - 10 * h : 1 / (1 + 10 * h);
            for (int n = 1; n <= 10; ++n) {
                integ->step(s, f, h);
                EXPECT_NEAR(s.v[0].x(), std::pow(factor, n), 1e-12)
                    << toString(kind) << " h=" << h << " n=" << n;
            }
        }
    }
    // dt = 0.2: forward Euler oscillates with constant amplitude (|1 - 10 h| = 1).
}

TEST(LinearSolvers, CgAndCholmodGiveTheSameStep) {
    const ClothMesh mesh = makeGrid(12, 12, 1, 1, Vec3::Zero());
    Material mat;
    mat.stretch = 5000;
    std::vector<char> pins(144, 0);
    pins[0] = pins[11] = 1;
    ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), pins, mat);
    f.setGravity(Vec3(0, -9.81, 0));
    for (IntegratorKind kind : {IntegratorKind::BackwardEuler, IntegratorKind::BDF2}) {
        auto cg = makeImplicitIntegrator(kind, f, makeCgSolver(1e-15, 5000));
        auto chol = makeImplicitIntegrator(kind, f, makeCholmodSolver());
        auto amd = makeImplicitIntegrator(kind, f, makeCholmodSolver(CholmodOrdering::Amd));
        ClothState a, b, c;
        a.x = b.x = c.x = mesh.rest;
        a.v = b.v = c.v = Vec3Array(144, Vec3::Zero());
        for (int n = 0; n < 5; ++n) {
            cg->step(a, f, 0.01);
            chol->step(b, f, 0.01);
            amd->step(c, f, 0.01);
            ASSERT_TRUE(cg->lastSolveSucceeded() && chol->lastSolveSucceeded());
        }
        for (Index i = 0; i < 144; ++i) {
            EXPECT_LT((a.x[i] - b.x[i]).norm(), 1e-8);
            EXPECT_LT((a.v[i] - b.v[i]).norm(), 1e-8);
            EXPECT_LT((c.v[i] - b.v[i]).norm(), 1e-8);
        }
    }
}

TEST(Pins, APinnedVertexNeverMovesUnderAnyIntegrator) {
    for (IntegratorKind kind :
         {IntegratorKind::ForwardEuler, IntegratorKind::SymplecticEuler, IntegratorKind::Verlet,
          IntegratorKind::RK4, IntegratorKind::BackwardEuler, IntegratorKind::BDF2}) {
        for (Real lambda : {0.0, 1.0}) {
            IntegratorSettings s;
            s.kind = kind;
            // Forward Euler grows at any dt: keep its growth over 100 steps small.
            s.dt = isImplicit(kind) ? 0.01 : kind == IntegratorKind::ForwardEuler ? 2e-5 : 2e-4;
            s.filter = isImplicit(kind) ? 0 : lambda;
            s.solver =
                kind == IntegratorKind::BDF2 ? LinearSolverKind::Cholmod : LinearSolverKind::CG;
            const auto corners = gridCorners(8, 8);
            Cloth cloth(makeGrid(8, 8, 1, 1, Vec3(0, 1, 0)), Material{}, {corners[0], corners[1]},
                        s);
            const Vec3 p0 = cloth.positions()[corners[0]], p1 = cloth.positions()[corners[1]];
            cloth.externalForces()[corners[0]] = Vec3(100, 100, 100);  // even when pushed
            for (int n = 0; n < 100; ++n)
                ASSERT_TRUE(cloth.step(s.dt, Vec3(0, -9.81, 0))) << toString(kind);
            EXPECT_EQ(cloth.positions()[corners[0]], p0) << toString(kind);
            EXPECT_EQ(cloth.positions()[corners[1]], p1) << toString(kind);
            EXPECT_EQ(cloth.velocities()[corners[0]], Vec3::Zero());
            EXPECT_LT(cloth.positions()[corners[3]].y(), 1.0);  // the free corner fell
        }
    }
}

TEST(Energy, UndampedUnforcedClothConservesEnergyOverThousandSteps) {
    Material mat;
    mat.damping_model = DampingModel::None;
    mat.air_friction = 0;
    const ClothMesh mesh = makeGrid(10, 10, 1, 1, Vec3::Zero());
    for (IntegratorKind kind :
         {IntegratorKind::SymplecticEuler, IntegratorKind::Verlet, IntegratorKind::RK4}) {
        IntegratorSettings s;
        s.kind = kind;
        Cloth cloth(mesh, mat, {}, s);
        const Real dt = 0.05 * cloth.predictedMaxDt();
        // A smooth initial deformation: stretched by 2 % and bulged.
        auto st = cloth.saveState();
        for (Vec3& p : st.x)
            p = Vec3(1.02 * p.x(), 0.05 * std::cos(M_PI * p.x()) * std::cos(M_PI * p.z()),
                     1.02 * p.z());
        cloth.restoreState(st);
        const Vec3 g = Vec3::Zero();
        const Real e0 = cloth.kineticEnergy() + cloth.potentialEnergy(g);
        Real worst = 0;
        for (int n = 0; n < 1000; ++n) {
            ASSERT_TRUE(cloth.step(dt, g));
            worst = std::max(worst,
                             std::abs(cloth.kineticEnergy() + cloth.potentialEnergy(g) - e0) / e0);
        }
        EXPECT_LT(worst, 0.01) << toString(kind);
        EXPECT_GT(cloth.kineticEnergy(), 0.01 * e0);  // it did move
    }
}

TEST(Threads, OneAndTwoThreadsGiveEqualResults) {
    const auto run = [](int threads, IntegratorKind kind, Real lambda, LinearSolverKind solver) {
        omp_set_num_threads(threads);
        IntegratorSettings s;
        s.kind = kind;
        s.solver = solver;
        s.filter = lambda;
        s.dt = isImplicit(kind) ? 0.005 : 1e-4;
        Material mat;
        mat.air_friction = 0.01;
        // 64^2 = 4096 vertices: large enough for the parallel paths (parallel.h).
        const auto c = gridCorners(64, 64);
        Cloth cloth(makeGrid(64, 64, 1, 1, Vec3::Zero()), mat, {c[0], c[1]}, s);
        for (int n = 0; n < 4; ++n) cloth.step(s.dt, Vec3(0, -9.81, 0));
        return cloth.positions();
    };
    const int saved = omp_get_max_threads();
    using L = LinearSolverKind;
    for (auto [kind, lambda, solver] :
         {std::tuple{IntegratorKind::SymplecticEuler, 1.0, L::CG},
          std::tuple{IntegratorKind::SymplecticEuler, 0.0, L::CG},
          std::tuple{IntegratorKind::RK4, 0.0, L::CG},
          std::tuple{IntegratorKind::BackwardEuler, 0.0, L::CG},
          std::tuple{IntegratorKind::BackwardEuler, 0.0, L::Multigrid}}) {
        const Vec3Array one = run(1, kind, lambda, solver), two = run(2, kind, lambda, solver);
        for (std::size_t i = 0; i < one.size(); ++i)
            ASSERT_EQ(one[i], two[i]) << toString(kind) << " vertex " << i;
    }
    omp_set_num_threads(saved);
}

// ---- the dt-consistent velocity filter (filter_schedule.h) -----------------------------

namespace {

// A 12 x 12 hanging sheet (two corners pinned, projected damping), the filter at lambda 1.
struct FilterSheet {
    ClothMesh mesh = makeGrid(12, 12, 0.4, 0.4, Vec3(0, 1, 0));
    Material mat;
    std::vector<Index> pins{0, 11};
    FilterSheet() {
        mat.mass = 0.1, mat.stretch = 1000, mat.shear = 100, mat.bend = 10;
        mat.damping_model = DampingModel::Projected, mat.damping = 0.02;
    }
    IntegratorSettings settings(IntegratorKind kind, Real dt, Real lambda, FilterForm form) const {
        IntegratorSettings s;
        s.kind = kind, s.dt = dt, s.filter = lambda, s.filter_form = form;
        return s;
    }
    // Final positions after `duration` (empty when a step failed).
    Vec3Array run(const IntegratorSettings& s, Real duration) const {
        Cloth c(mesh, mat, pins, s);
        const long long n = std::max(1LL, std::llround(duration / s.dt));
        const Real h = duration / Real(n);  // every run ends at the same time
        for (long long k = 0; k < n; ++k)
            if (!c.step(h, Vec3(0, -9.81, 0))) return {};
        return c.positions();
    }
};

Real rms(const Vec3Array& a, const Vec3Array& b) {
    Real sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).squaredNorm();
    return std::sqrt(sum / Real(a.size()));
}

}  // namespace

// The filtered run's distance to the unfiltered reference (RK4 at a small dt) falls at
// least first order over 4 halvings of dt, from a dt past the unfiltered limit (where
// the filter must act) down; the thesis' form, at full strength every step, does not
// converge (its distance grows as dt falls). RK4 is left out: below its first rung its
// distance to the reference is at round-off, so no slope can be read.
TEST(ConsistentFilter, ConvergesToTheUnfilteredRunAtFirstOrder) {
    FilterSheet sheet;
    const Real T = 0.2;
    for (IntegratorKind kind :
         {IntegratorKind::SymplecticEuler, IntegratorKind::ForwardEuler, IntegratorKind::Verlet}) {
        SCOPED_TRACE(std::string(toString(kind)));
        const Real free = empiricalMaxDt(sheet.mesh, sheet.mat, sheet.pins,
                                         sheet.settings(kind, 1e-4, 0, FilterForm::Consistent));
        ASSERT_GT(free, 0);
        const Vec3Array ref =
            sheet.run(sheet.settings(IntegratorKind::RK4, 2e-5, 0, FilterForm::Consistent), T);
        ASSERT_FALSE(ref.empty());
        // The ladder starts past the unfiltered limit: at a dt where the unfiltered run
        // fails within T. The bisection's trials (1000 steps from the stiffest mode, an
        // energy-envelope test) see a slow growth that a run of T from rest does not, so
        // the top rung is raised from 1.2x the bisected dt_max until the run fails.
        Real top = 1.2 * free;
        for (int k = 0;
             k < 4 && !sheet.run(sheet.settings(kind, top, 0, FilterForm::Consistent), T).empty();
             ++k)
            top *= 1.1;
        ASSERT_TRUE(sheet.run(sheet.settings(kind, top, 0, FilterForm::Consistent), T).empty())
            << "the unfiltered run at " << top / free << "x its dt_max should fail";
        std::vector<Real> consistent, thesis;
        for (int k = 0; k <= 4; ++k) {
            const Real dt = top * std::ldexp(1.0, -k);
            const Vec3Array a = sheet.run(sheet.settings(kind, dt, 1, FilterForm::Consistent), T);
            const Vec3Array b = sheet.run(sheet.settings(kind, dt, 1, FilterForm::Thesis), T);
            ASSERT_FALSE(a.empty()) << dt;
            ASSERT_FALSE(b.empty()) << dt;
            consistent.push_back(rms(a, ref));
            thesis.push_back(rms(b, ref));
        }
        for (int k = 1; k <= 4; ++k)
            EXPECT_GE(consistent[k - 1] / consistent[k], 1.8)
                << "halving " << k << ": " << consistent[k - 1] << " -> " << consistent[k];
        // At the smallest dt the consistent run is as close as the unfiltered one.
        const Vec3Array plain =
            sheet.run(sheet.settings(kind, top / 16, 0, FilterForm::Consistent), T);
        ASSERT_FALSE(plain.empty());
        EXPECT_NEAR(consistent[4], rms(plain, ref), 0.01 * rms(plain, ref));
        EXPECT_GT(thesis[4], thesis[1]) << "the thesis' form was expected not to converge";
        EXPECT_GT(thesis[4], 100 * consistent[4]);
    }
}

// Past the unfiltered limit the consistent form still buys >= 1.25x dt (bisection), for
// every explicit integrator (Verlet and RK4 gained 1.01x and 1.08x when they filtered
// after the step only).
TEST(ConsistentFilter, BuysAQuarterMoreDtThanUnfiltered) {
    FilterSheet sheet;
    for (IntegratorKind kind : {IntegratorKind::SymplecticEuler, IntegratorKind::ForwardEuler,
                                IntegratorKind::Verlet, IntegratorKind::RK4}) {
        const Real free = empiricalMaxDt(sheet.mesh, sheet.mat, sheet.pins,
                                         sheet.settings(kind, 1e-4, 0, FilterForm::Consistent));
        const Real filtered = empiricalMaxDt(sheet.mesh, sheet.mat, sheet.pins,
                                             sheet.settings(kind, 1e-4, 1, FilterForm::Consistent));
        EXPECT_GE(filtered, 1.25 * free)
            << toString(kind) << ": " << filtered << " against " << free;
        std::printf("%s: dt_max %.3g unfiltered, %.3g consistent filter (%.2fx)\n",
                    std::string(toString(kind)).c_str(), free, filtered, filtered / free);
    }
}

// Below the unfiltered limit the consistent form does nothing (strength 0), so the run
// is the unfiltered one bit for bit.
TEST(ConsistentFilter, IdleWhereTheUnfilteredStepIsStable) {
    FilterSheet sheet;
    const Real dt = 2e-4;  // ~0.35x the symplectic dt_max of the sheet
    const Vec3Array a = sheet.run(
        sheet.settings(IntegratorKind::SymplecticEuler, dt, 1, FilterForm::Consistent), 0.05);
    const Vec3Array b = sheet.run(
        sheet.settings(IntegratorKind::SymplecticEuler, dt, 0, FilterForm::Consistent), 0.05);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
}
