// Fluid behaviour (thesis 9.1): conservation laws, water at rest, boundaries that hold,
// robustness, determinism across thread counts, and input errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "core/error.h"
#include "fluid/fluid.h"
#include "spatial/hierarchical_hash.h"

using namespace tomato;
using namespace tomato::fluid;

namespace {

const Vec3 kGravity(0, -9.81, 0);
constexpr Real kSpacing = 0.02;

FluidSettings settingsFor(SolverKind kind) {
    FluidSettings s;
    s.name = "water";
    s.solver = kind;
    s.radius = 2 * kSpacing;
    s.stiffness = 1000;
    s.viscosity = 0.05;
    s.wall_friction = 20;
    if (kind == SolverKind::SPH) s.stiffness = 1000, s.dt = 0.0005, s.xsph = 0.1;
    // XSPH damps the particle-scale noise at rest (measured at 0.4 s in the tank below,
    // mean / max speed: dfsph 0.055 / 0.16 m/s without, 0.023 / 0.072 with 0.1).
    // Clavet: XSPH 0.3 lowers its speeds (0.16 / 0.33) but not its kinetic energy's
    // decay from the first frames, so it runs without.
    if (kind == SolverKind::Clavet) s.stiffness = 100, s.dt = 0.001;
    if (kind == SolverKind::DFSPH) s.dt = 0.004, s.xsph = 0.1;
    return s;
}

EmitterSettings block(const Vec3& lo, const Vec3& hi, const Vec3& v = Vec3::Zero()) {
    EmitterSettings e;
    e.kind = EmitterKind::Block;
    e.min = lo, e.max = hi, e.spacing = kSpacing, e.velocity = v;
    return e;
}

Boundary tank(const Vec3& lo, const Vec3& hi) {
    Boundary b;
    b.kind = Boundary::Kind::Box;
    b.name = "tank";
    b.min = lo, b.max = hi, b.inside = true;
    return b;
}

bool allInside(const Fluid& f, const Vec3& lo, const Vec3& hi) {
    for (const Vec3& x : f.positions())
        if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) return false;
    return true;
}

}  // namespace

class FluidAtRest : public ::testing::TestWithParam<SolverKind> {};

// Water at rest in a box stays at rest: kinetic energy decays, nobody leaves, and the
// incompressible solver gives the hydrostatic pressure rho g (H - y).
TEST_P(FluidAtRest, StaysAtRestInATank) {
    const SolverKind kind = GetParam();
    const Vec3 lo(0, 0, 0), hi(0.16, 0.3, 0.16);
    const Real H = 0.16;
    FluidSettings s = settingsFor(kind);
    if (kind == SolverKind::SPH) s.stiffness = 300, s.dt = 0.0008;  // shorter test
    Fluid f(s, {block(lo, Vec3(0.16, H, 0.16))}, {tank(lo, hi)});
    const Real m0 = f.mass();
    const Index n0 = f.particleCount();
    Real ke_early = 0;
    for (int frame = 0; frame < 12; ++frame) {
        f.advance(1.0 / 30, kGravity, frame / 30.0);
        if (frame == 2) ke_early = f.kineticEnergy();
    }
    const Real ke = f.kineticEnergy();
    Real vmax = 0;
    for (const Vec3& v : f.velocities()) vmax = std::max(vmax, v.norm());
    EXPECT_TRUE(allInside(f, lo, hi));
    EXPECT_EQ(f.mass(), m0);
    EXPECT_EQ(f.particleCount(), n0);
    EXPECT_LT(ke, 0.5 * ke_early);
    // Mean and largest speed well below the free-fall speed scale sqrt(g H) ~ 1.25 m/s
    // (measured mean / max: sph 0.021 / 0.062, dfsph 0.023 / 0.072, clavet 0.21 / 0.59;
    // clavet's relaxation keeps ringing: its compression waves are undamped).
    const Real mean = std::sqrt(2 * ke / m0);
    if (kind == SolverKind::SPH) {
        EXPECT_LT(mean, 0.035);
        EXPECT_LT(vmax, 0.12);
    }
    if (kind == SolverKind::DFSPH) {
        EXPECT_LT(mean, 0.04);
        EXPECT_LT(vmax, 0.12);
    }
    if (kind == SolverKind::Clavet) {
        EXPECT_LT(mean, 0.3);
        EXPECT_LT(vmax, 0.8);
    }
    if (kind == SolverKind::DFSPH) {
        // Depth from the free surface where it is now: the column settles by about a
        // quarter spacing (5 mm, i.e. 5 % of the probed depths) as the bottom layer
        // rests at the wall clamp, so the fill height H is not the surface any more.
        // The surface is half a spacing above the top layer of the central column.
        auto central = [](const Vec3& x) {
            return x.x() > 0.04 && x.x() < 0.12 && x.z() > 0.04 && x.z() < 0.12;
        };
        Real top = 0;
        for (const Vec3& x : f.positions())
            if (central(x)) top = std::max(top, x.y());
        Real layer = 0;
        int count = 0;
        for (const Vec3& x : f.positions())
            if (central(x) && x.y() > top - 0.5 * kSpacing) layer += x.y(), ++count;
        const Real surface = layer / count + 0.5 * kSpacing;
        EXPECT_LT(surface, H + 0.25 * kSpacing);
        EXPECT_GT(surface, H - 0.5 * kSpacing);
        Real sum = 0, ref = 0;
        for (Index i = 0; i < f.particleCount(); ++i) {
            const Vec3& x = f.positions()[i];
            if (x.y() < 0.03 || x.y() > 0.09 || !central(x)) continue;
            sum += f.pressures()[i];
            ref += 1000 * 9.81 * (surface - x.y());
        }
        EXPECT_NEAR(sum / ref, 1.0, 0.05);
        // And it settles: over the second second the kinetic energy keeps falling, to
        // a mean speed of about 0.008 m/s. With the density solve's warm start at 0.85
        // of last step's stiffness the column keeps ringing at 0.03 m/s however long it
        // runs; the check fails there.
        Real speed = 0;
        int frames = 0;
        for (int frame = 12; frame < 60; ++frame) {
            f.advance(1.0 / 30, kGravity, frame / 30.0);
            if (frame >= 45) speed += std::sqrt(2 * f.kineticEnergy() / m0), ++frames;
        }
        EXPECT_LT(speed / frames, 0.015);
        EXPECT_TRUE(allInside(f, lo, hi));
    }
}

INSTANTIATE_TEST_SUITE_P(Solvers, FluidAtRest,
                         ::testing::Values(SolverKind::SPH, SolverKind::DFSPH, SolverKind::Clavet),
                         [](const auto& info) { return std::string(solverName(info.param)); });

class FluidFree : public ::testing::TestWithParam<SolverKind> {};

// Two blocks colliding in free space, no gravity: linear momentum is conserved (pair
// forces are equal and opposite) and mass exactly so.
TEST_P(FluidFree, ConservesMomentumAndMass) {
    FluidSettings s = settingsFor(GetParam());
    s.xsph = 0.05;  // symmetric too
    Fluid f(s,
            {block(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1), Vec3(1, 0, 0)),
             block(Vec3(0.13, 0.01, 0.0), Vec3(0.23, 0.11, 0.1), Vec3(-0.5, 0, 0.1))},
            {});
    const Vec3 p0 = f.momentum();
    const Real m0 = f.mass();
    for (int frame = 0; frame < 4; ++frame) f.advance(0.02, Vec3::Zero(), frame * 0.02);
    const Vec3 p1 = f.momentum();
    EXPECT_LT((p1 - p0).norm(), 1e-9 * (p0.norm() + m0));
    EXPECT_EQ(f.mass(), m0);
    // They did interact: velocities are no longer the initial two.
    EXPECT_GT(f.kineticEnergy(), 0);
}

// Coincident and nearly coincident particles give finite results.
TEST_P(FluidFree, CoincidentParticlesStayFinite) {
    FluidSettings s = settingsFor(GetParam());
    EmitterSettings a = block(Vec3(0, 0, 0), Vec3(0.08, 0.08, 0.08));
    EmitterSettings b = a;  // exactly on top of a
    EmitterSettings c = a;
    c.min += Vec3::Constant(1e-12), c.max += Vec3::Constant(1e-12);  // nearly
    Fluid f(s, {a, b, c}, {tank(Vec3(-0.1, -0.1, -0.1), Vec3(0.2, 0.2, 0.2))});
    EXPECT_NO_THROW(f.advance(0.01, kGravity, 0));
    for (const Vec3& x : f.positions()) ASSERT_TRUE(x.allFinite());
    for (Real r : f.densities()) ASSERT_TRUE(std::isfinite(r));
    for (Real p : f.pressures()) ASSERT_TRUE(std::isfinite(p));
}

INSTANTIATE_TEST_SUITE_P(Solvers, FluidFree,
                         ::testing::Values(SolverKind::SPH, SolverKind::DFSPH, SolverKind::Clavet),
                         [](const auto& info) { return std::string(solverName(info.param)); });

// A small dam break: same result bit for bit with 1 and 2 threads (default search,
// spatial::HierarchicalHash).
TEST(Fluid, OneAndTwoThreadsAgree) {
    for (SolverKind kind : {SolverKind::SPH, SolverKind::DFSPH}) {
        auto run = [&](int threads) {
            omp_set_num_threads(threads);
            Fluid f(settingsFor(kind), {block(Vec3(0, 0, 0), Vec3(0.1, 0.2, 0.1))},
                    {tank(Vec3(0, 0, 0), Vec3(0.3, 0.3, 0.1))});
            for (int frame = 0; frame < 3; ++frame) f.advance(0.02, kGravity, frame * 0.02);
            return f.positions();
        };
        const Vec3Array one = run(1), two = run(2);
        omp_set_num_threads(2);
        ASSERT_EQ(one.size(), two.size());
        for (std::size_t i = 0; i < one.size(); ++i)
            ASSERT_EQ(one[i], two[i]) << solverName(kind) << " particle " << i;
    }
}

// The same for WCSPH with any other search plugged in (no reordering then): the
// default hierarchical hash and a brute-force list give the same motion up to rounding.
TEST(Fluid, AnotherNeighbourSearchGivesTheSameMotion) {
    class BruteForce final : public spatial::NeighbourSearch {
      public:
        void build(const Vec3Array& x, Real r, spatial::NeighbourLists& out) override {
            out.offsets.assign(1, 0), out.indices.clear();
            for (std::size_t i = 0; i < x.size(); ++i) {
                for (std::size_t j = 0; j < x.size(); ++j)
                    if ((x[i] - x[j]).squaredNorm() <= r * r) out.indices.push_back(Index(j));
                out.offsets.push_back(Index(out.indices.size()));
            }
        }
        const char* name() const override { return "brute force"; }
    };
    auto run = [&](bool brute) {
        FluidSettings s = settingsFor(SolverKind::SPH);
        s.reorder_interval = 0;  // keep indices comparable
        Fluid f(s, {block(Vec3(0, 0, 0), Vec3(0.1, 0.2, 0.1))},
                {tank(Vec3(0, 0, 0), Vec3(0.3, 0.3, 0.1))});
        if (brute) f.setNeighbourSearch(std::make_unique<BruteForce>());
        for (int frame = 0; frame < 2; ++frame) f.advance(0.01, kGravity, frame * 0.01);
        return f.positions();
    };
    const Vec3Array hash = run(false), brute = run(true);
    ASSERT_EQ(hash.size(), brute.size());
    for (std::size_t i = 0; i < hash.size(); ++i)
        ASSERT_LT((hash[i] - brute[i]).norm(), 1e-9) << "particle " << i;
}

// DFSPH keeps the density error under 1 % in a dam break at a step 8x the weakly
// compressible one.
TEST(Fluid, DfsphKeepsDensityErrorUnderOnePercent) {
    FluidSettings s = settingsFor(SolverKind::DFSPH);
    s.dt = 0.004;
    s.density_tolerance = 0.0005;
    Fluid f(s, {block(Vec3(0, 0, 0), Vec3(0.1, 0.2, 0.1))},
            {tank(Vec3(0, 0, 0), Vec3(0.4, 0.3, 0.1))});
    Real worst = 0;
    for (int frame = 0; frame < 6; ++frame) {
        const FrameStats st = f.advance(1.0 / 30, kGravity, frame / 30.0);
        worst = std::max(worst, st.mean_density_error);
        EXPECT_LT(st.max_density_error, 0.05);
        EXPECT_GT(st.mean_iterations, 0);
    }
    EXPECT_LT(worst, 0.01);
}

// DFSPH runs a CFL-adaptive dam break through the impact on the far wall and the
// splash against the tank's ceiling (the scene of scenes/dam_break.tomato at spacing
// 2 cm, 2000 particles). A divergence solve or warm start that acts on splash
// particles kicks them to 10-200 m/s there; the CFL step then falls below min_dt and
// the run stops at t = 0.6 s (InstabilityError).
TEST(Fluid, DfsphDamBreakSurvivesTheWallImpact) {
    FluidSettings s = settingsFor(SolverKind::DFSPH);
    s.viscosity = 0.01, s.wall_friction = 0, s.xsph = 0.05;
    s.cfl = 0.4, s.dt = 0.005;
    const Vec3 lo(0, 0, 0), hi(0.8, 0.6, 0.2);
    // One thread: a behaviour test, and two spinning OpenMP threads on a loaded 2-core
    // machine make it 25x slower (18 s instead of 0.7 s).
    const int saved_threads = omp_get_max_threads();
    omp_set_num_threads(1);
    Fluid f(s, {block(lo, Vec3(0.2, 0.4, 0.2))}, {tank(lo, hi)});
    Real err_sum = 0, worst = 0;
    int steps = 0;
    bool cfl_limited = false;
    for (int frame = 0; frame < 42; ++frame) {  // 0.7 s: the front reaches x = 0.8 m at ~0.3 s
        FrameStats st;
        ASSERT_NO_THROW(st = f.advance(1.0 / 60, kGravity, frame / 60.0)) << "frame " << frame;
        err_sum += st.mean_density_error * st.steps, steps += st.steps;
        worst = std::max(worst, st.max_density_error);
        ASSERT_TRUE(allInside(f, lo, hi)) << "frame " << frame;
        // Free fall from 0.4 m gives 2.8 m/s, the splash up the far wall ~5 m/s.
        for (const Vec3& v : f.velocities()) ASSERT_LT(v.norm(), 8.0) << "frame " << frame;
        // CFL-limited at the impact on the far wall (frames 19-27, 0.32-0.47 s; before
        // and after it the step is s.dt = 5 ms and a frame's dt_min only the even split
        // of its last two steps, 3.3 ms, so a per-frame "dt_min < 4 ms" would check
        // nothing: a late falling droplet would make it fail or pass)...
        if (frame >= 19 && frame <= 27) cfl_limited = cfl_limited || st.dt_max < 0.8 * s.dt;
        ASSERT_GT(st.dt_min, 2e-4);  // ...but never crawling (~1e-6 where it blows up)
    }
    EXPECT_TRUE(cfl_limited);
    EXPECT_LT(err_sum / steps, 0.01);
    EXPECT_LT(worst, 0.25);  // measured 19 %; WCSPH at stiffness 800: 15 %
    omp_set_num_threads(saved_threads);
}

// The worst-particle stopping rule (FluidSettings::max_density_tolerance): on a small
// collapse hitting the far wall the density solve must keep sweeping where the mean
// rule alone stops, and the run must stay inside the tank. It does NOT bound the
// measured worst compression (16.7 % at the impact with and without a 1 % bound):
// that particle's compression comes after the solve (the linear density
// prediction and the wall clamp), see docs/fluid.md "Known limits".
TEST(Fluid, DfsphWorstParticleRuleSweepsLonger) {
    const int saved_threads = omp_get_max_threads();
    omp_set_num_threads(1);
    auto sweeps_of = [](Real bound) {
        FluidSettings s = settingsFor(SolverKind::DFSPH);
        s.viscosity = 0.01, s.wall_friction = 0, s.xsph = 0.05;
        s.cfl = 0.3, s.dt = 0.005;
        s.max_density_tolerance = bound;
        const Vec3 lo(0, 0, 0), hi(0.4, 0.6, 0.2);
        Fluid f(s, {block(lo, Vec3(0.2, 0.4, 0.2))}, {tank(lo, hi)});
        Real sweeps = 0;
        for (int frame = 0; frame < 24; ++frame) {  // 0.4 s: the front hits x = 0.4 m at ~0.15 s
            const FrameStats st = f.advance(1.0 / 60, kGravity, frame / 60.0);
            sweeps += st.mean_iterations * st.steps;
            EXPECT_TRUE(allInside(f, lo, hi)) << "frame " << frame;
        }
        return sweeps;
    };
    // Bound 0.1 %, not 0.2 %: with the warm start the worst predicted compression is
    // small, so at 0.2 % the rule adds only 6 % sweeps, at 0.1 % 26 %.
    const Real mean_only = sweeps_of(0), bounded = sweeps_of(0.001);
    EXPECT_GT(bounded, 1.1 * mean_only);
    omp_set_num_threads(saved_threads);
}

// A one-layer sheet of water falling onto the floor: every particle is deficient (a
// lattice sheet sees 8 of 26 neighbours), so the divergence solve leaves it to the
// density solve. Its rates then are not that solve's residual: counted, they would hold
// the mean over the tolerance and each solve would sweep to its cap near the floor (as
// splash particles do in the 1e4 dam break at cfl 0.2).
TEST(Fluid, DfsphDivergenceSolveConvergesBesideDeficientParticles) {
    FluidSettings s = settingsFor(SolverKind::DFSPH);
    s.cfl = 0.2, s.dt = 0.002;
    const Vec3 lo(0, 0, 0), hi(0.2, 0.2, 0.2);
    // One layer, one spacing thick, within h = 0.04 of the floor, falling at 1 m/s.
    Fluid f(s, {block(Vec3(0.01, 0.02, 0.01), Vec3(0.19, 0.04, 0.19), Vec3(0, -1, 0))},
            {tank(lo, hi)});
    ASSERT_GT(f.particleCount(), 50);
    int steps = 0;
    for (int frame = 0; frame < 3; ++frame) {
        const FrameStats st = f.advance(0.004, kGravity, frame * 0.004);
        steps += st.steps;
        EXPECT_EQ(st.capped_solves, 0) << "frame " << frame;
        EXPECT_LT(st.mean_iterations, 20) << "frame " << frame;
    }
    EXPECT_GT(steps, 0);
    EXPECT_TRUE(allInside(f, lo, hi));
}

// CFL stepping lands exactly on the frame end and reports its steps.
TEST(Fluid, CflSubStepsLandOnTheFrame) {
    FluidSettings s = settingsFor(SolverKind::DFSPH);
    s.cfl = 0.4;
    s.dt = 0.01;
    Fluid f(s, {block(Vec3(0, 0.1, 0), Vec3(0.06, 0.16, 0.06))},
            {tank(Vec3(0, 0, 0), Vec3(0.2, 0.3, 0.2))});
    const FrameStats st = f.advance(1.0 / 25, kGravity, 0);
    ASSERT_EQ(int(st.dts.size()), st.steps);
    Real sum = 0;
    for (Real dt : st.dts) {
        sum += dt;
        EXPECT_LE(dt, 0.01 + 1e-15);
    }
    EXPECT_NEAR(sum, 1.0 / 25, 1e-12);
    EXPECT_GE(st.steps, 4);
}

// A nozzle pours the expected number of particles over its interval.
TEST(Fluid, NozzlePoursOverItsInterval) {
    FluidSettings s = settingsFor(SolverKind::DFSPH);
    EmitterSettings e;
    e.kind = EmitterKind::Nozzle;
    e.center = Vec3(0.1, 0.25, 0.1), e.direction = Vec3(0, -1, 0), e.radius = 0.03, e.speed = 1.0;
    e.from = 0.0, e.to = 0.1, e.spacing = kSpacing;
    Fluid f(s, {e}, {tank(Vec3(0, 0, 0), Vec3(0.2, 0.3, 0.2))});
    const Index per_layer = f.particleCount();  // the layer due at t = 0
    EXPECT_GT(per_layer, 0);
    for (int frame = 0; frame < 6; ++frame) f.advance(0.025, kGravity, frame * 0.025);
    // Layers every spacing / speed = 0.02 s over [0, 0.1]: 6 of them.
    EXPECT_EQ(f.particleCount(), 6 * per_layer);
    EXPECT_TRUE(allInside(f, Vec3(0, 0, 0), Vec3(0.2, 0.3, 0.2)));
}

// A triangle-mesh floor (Akinci boundary samples + swept test) holds falling water.
TEST(Fluid, MeshFloorLeaksNothing) {
    Boundary floor;
    floor.kind = Boundary::Kind::Mesh;
    floor.name = "plate";
    floor.vertices = {Vec3(-0.3, 0, -0.3), Vec3(0.4, 0, -0.3), Vec3(0.4, 0, 0.4),
                      Vec3(-0.3, 0, 0.4)};
    floor.triangles = {Vec3i(0, 1, 2), Vec3i(0, 2, 3)};
    FluidSettings s = settingsFor(SolverKind::DFSPH);
    Fluid f(s, {block(Vec3(0, 0.05, 0), Vec3(0.08, 0.13, 0.08), Vec3(0, -2, 0))}, {floor});
    EXPECT_GT(f.boundarySamples().size(), 0);
    for (int frame = 0; frame < 8; ++frame) f.advance(0.02, kGravity, frame * 0.02);
    for (const Vec3& x : f.positions()) ASSERT_GT(x.y(), 0);
}

// WCSPH far past its step limit blows up while staying finite for a while; that is
// reported as an instability (status 3 from `tomato run`), not written out.
TEST(FluidErrors, BlownUpFluidIsAnInstability) {
    FluidSettings s = settingsFor(SolverKind::SPH);
    s.viscosity = 0, s.xsph = 0;
    s.dt = 4 * s.radius / std::sqrt(s.stiffness);  // 4 h / c: far past the step limit (~1.2 h / c)
    Fluid f(s, {block(Vec3(0, 0, 0), Vec3(0.1, 0.2, 0.1))},
            {tank(Vec3(0, 0, 0), Vec3(0.3, 0.3, 0.1))});
    try {
        for (int frame = 0; frame < 50; ++frame) f.advance(0.02, kGravity, frame * 0.02);
        FAIL() << "no instability reported";
    } catch (const InstabilityError& e) {
        EXPECT_THAT(e.what(), ::testing::AnyOf(::testing::HasSubstr("mean density error"),
                                               ::testing::HasSubstr("non-finite")));
        EXPECT_THAT(e.what(), ::testing::HasSubstr("fluid \"water\" (sph)"));
        EXPECT_THAT(e.what(), ::testing::HasSubstr("at step"));
    }
}

TEST(FluidErrors, EmptyBlockIsAnInputError) {
    EXPECT_THAT(
        [] {
            Fluid(settingsFor(SolverKind::SPH), {block(Vec3(0, 0, 0), Vec3(0.1, 0.005, 0.1))}, {});
        },
        ::testing::ThrowsMessage<InputError>(::testing::AllOf(
            ::testing::HasSubstr("fluid 'water'"), ::testing::HasSubstr("no particles"))));
    EmitterSettings nozzle;
    nozzle.kind = EmitterKind::Nozzle;
    nozzle.radius = 0.03, nozzle.speed = 0, nozzle.spacing = kSpacing;
    EXPECT_THROW(Fluid(settingsFor(SolverKind::SPH), {nozzle}, {}), InputError);
    EXPECT_THROW(Fluid(settingsFor(SolverKind::SPH), {}, {}), InputError);
}

TEST(FluidErrors, FluidStartingInsideASolidIsRejected) {
    // Block pokes out of the tank.
    EXPECT_THAT(
        [] {
            Fluid(settingsFor(SolverKind::DFSPH), {block(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1))},
                  {tank(Vec3(0.02, 0, 0), Vec3(0.3, 0.3, 0.3))});
        },
        ::testing::ThrowsMessage<InputError>(
            ::testing::AllOf(::testing::HasSubstr("fluid 'water'"), ::testing::HasSubstr("tank"))));
    // Block below a floor plane.
    Boundary plane;
    plane.kind = Boundary::Kind::Plane, plane.name = "floor", plane.point = Vec3(0, 0.05, 0);
    EXPECT_THROW(
        Fluid(settingsFor(SolverKind::SPH), {block(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1))}, {plane}),
        InputError);
}

TEST(FluidErrors, BadSettingsAreInputErrors) {
    FluidSettings s = settingsFor(SolverKind::SPH);
    s.radius = -1;
    EXPECT_THROW(Fluid(s, {block(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1))}, {}), InputError);
    s = settingsFor(SolverKind::SPH);
    s.max_iterations = 0;
    EXPECT_THROW(Fluid(s, {block(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1))}, {}), InputError);
    EmitterSettings a = block(Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.1)), b = a;
    b.spacing = 0.01;
    EXPECT_THROW(Fluid(settingsFor(SolverKind::SPH), {a, b}, {}), InputError);
}
