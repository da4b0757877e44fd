// Velocity filter (sec. 4.4.2, Algorithm 1), power method and predicted dt_max (sec. 4.4.3,
// Algorithm 2, eq. 4.18), Boxerman criterion (eq. 4.6), and stiff / extreme cases.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "cloth/cloth.h"
#include "cloth/springs.h"
#include "cloth/stability.h"
#include "cloth/velocity_filter.h"
#include "core/error.h"

using namespace tomato;
using namespace tomato::cloth;

namespace {

Material undamped(Real k = 2000) {
    Material m;
    m.stretch = k, m.shear = k / 10, m.bend = k / 100;
    m.damping_model = DampingModel::None;
    m.air_friction = 0;
    return m;
}

// A grid with jittered rest positions: unequal masses and neighbour counts.
ClothMesh jitteredGrid(int n) {
    ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
    std::mt19937 rng(5);
    std::uniform_real_distribution<Real> u(-0.3, 0.3);
    for (Vec3& p : mesh.rest) p += Vec3(u(rng), 0, u(rng)) / n;
    return mesh;
}

Vec3 momentum(const ForceModel& f, const Vec3Array& v) {
    Vec3 p = Vec3::Zero();
    for (Index i = 0; i < f.vertexCount(); ++i) p += f.masses()[i] * v[i];
    return p;
}

}  // namespace

TEST(VelocityFilter, PreservesLinearMomentumWithUnequalMasses) {
    const ClothMesh mesh = jitteredGrid(9);
    const Material mat = undamped();
    ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), {}, mat);
    std::mt19937 rng(9);
    std::uniform_real_distribution<Real> u(-1, 1);
    Vec3Array v(f.vertexCount());
    for (Vec3& q : v) q = Vec3(u(rng), u(rng), u(rng));
    const Vec3 p0 = momentum(f, v);
    Real spread0 = 0;
    for (const Vec3& q : v) spread0 += (q - p0 / mat.mass).squaredNorm();
    Real previous_spread = 0;
    for (Real lambda : {4.0, 1.0, 0.5}) {  // decreasing lambda: stronger filtering
        VelocityFilter filter(f, lambda);
        Vec3Array w = v;
        filter.apply(w);
        EXPECT_LT((momentum(f, w) - p0).norm(), 1e-14) << lambda;
        Real spread = 0;
        for (const Vec3& q : w) spread += (q - p0 / mat.mass).squaredNorm();
        EXPECT_LT(spread, 0.95 * spread0) << lambda;  // it smooths
        if (previous_spread > 0) {
            EXPECT_LT(spread, previous_spread) << lambda;  // lambda controls the strength
        }
        previous_spread = spread;
    }
    {
        VelocityFilter filter(f, 1.0);
        Vec3Array w = v;
        filter.apply(w);
        Real spread = 0;
        for (const Vec3& q : w) spread += (q - p0 / mat.mass).squaredNorm();
        EXPECT_LT(spread, 0.5 * spread0);  // lambda = 1 is a strong low-pass
    }
    // A uniform velocity is left alone.
    VelocityFilter filter(f, 1.0);
    Vec3Array w(f.vertexCount(), Vec3(1, 2, 3));
    filter.apply(w);
    for (const Vec3& q : w) EXPECT_LT((q - Vec3(1, 2, 3)).norm(), 1e-14);
}

TEST(VelocityFilter, StructuralOptionExchangesOverStretchSpringsOnlyAndKeepsMomentum) {
    const ClothMesh mesh = jitteredGrid(9);
    const Material mat = undamped();
    const auto springs = buildSprings(mesh, mat);
    ForceModel f(springs, lumpedMasses(mesh, mat.mass), {}, mat);
    Index structural = 0;
    for (const Spring& s : springs) structural += s.kind == SpringKind::Structural;
    VelocityFilter all(f, 1.0), stretch(f, 1.0, FilterNeighbours::Structural);
    EXPECT_EQ(all.exchangeCount(), Index(springs.size()));
    EXPECT_EQ(stretch.exchangeCount(), structural);
    std::mt19937 rng(4);
    std::uniform_real_distribution<Real> u(-1, 1);
    Vec3Array v(f.vertexCount());
    for (Vec3& q : v) q = Vec3(u(rng), u(rng), u(rng));
    Vec3Array w = v;
    stretch.apply(w);
    EXPECT_LT((momentum(f, w) - momentum(f, v)).norm(), 1e-14);
    Real moved = 0;
    for (Index i = 0; i < f.vertexCount(); ++i) moved += (w[i] - v[i]).norm();
    EXPECT_GT(moved, 0.1 * f.vertexCount() * 0.1);  // it does filter
}

TEST(VelocityFilter, EqualMassesReproduceTheKernelWeightedAverage) {
    // A chain of three equal masses at distance d: vertex 1 has two neighbours. The rest
    // spacing is d, so the kernel sees d = 1 (distances in rest-spacing units).
    Material mat = undamped();
    const Real d = 0.1, lambda = 2;
    ForceModel f(
        {Spring{0, 1, d, 1, SpringKind::Structural}, Spring{1, 2, d, 1, SpringKind::Structural}},
        {1.0, 1.0, 1.0}, {}, mat);
    Vec3Array v = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 4)};
    VelocityFilter filter(f, lambda);
    EXPECT_DOUBLE_EQ(filter.restSpacing(), d);
    EXPECT_EQ(filter.capScale(), 1);
    filter.apply(v);
    const Real beta = lambda * std::exp(-lambda * 1.0);  // eq. 4.17 at one spacing
    // Middle vertex (norm = lambda + 2 beta, the ends have lambda + beta, so min picks the
    // middle's share): v1 = (lambda v1 + beta v0 + beta v2) / norm1.
    const Vec3 expect1 = (lambda * Vec3(0, 1, 0) + beta * Vec3(1, 0, 0) + beta * Vec3(0, 0, 4)) /
                         (lambda + 2 * beta);
    EXPECT_LT((v[1] - expect1).norm(), 1e-14);
    // End 0 exchanges the same momentum with 1: v0 = 1 + beta/norm1 (v1 - v0).
    const Vec3 expect0 =
        Vec3(1, 0, 0) + beta / (lambda + 2 * beta) * (Vec3(0, 1, 0) - Vec3(1, 0, 0));
    EXPECT_LT((v[0] - expect0).norm(), 1e-14);
}

TEST(VelocityFilter, NeverReversesAVelocityMode) {
    // Excessive filtering (lambda << 1) would flip the sign of the roughest modes; the cap
    // keeps every mode's factor >= 1 - kMaxRemoval. Power iteration on -F: no direction
    // has v . M F v < -tiny.
    const int n = 12;
    const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
    const Material mat = undamped();
    ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), {}, mat);
    for (Real lambda : {0.05, 0.3, 1.0}) {
        VelocityFilter filter(f, lambda);
        if (lambda < 0.5) {
            EXPECT_LT(filter.capScale(), 1) << lambda;
        }
        // The alternating (checkerboard) velocity and random ones.
        std::mt19937 rng(3);
        std::uniform_real_distribution<Real> u(-1, 1);
        for (int trial = 0; trial < 4; ++trial) {
            Vec3Array v(f.vertexCount());
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i)
                    v[i + n * j] = trial == 0 ? Vec3(((i + j) % 2) ? 1 : -1, 0, 0)
                                              : Vec3(u(rng), u(rng), u(rng));
            // Iterate G = I - F a few times to approach its top mode, then check F there.
            for (int it = 0; it < 60; ++it) {
                Vec3Array w = v;
                filter.apply(w);
                Real scale = 0;
                for (Index i = 0; i < f.vertexCount(); ++i)
                    v[i] -= w[i], scale = std::max(scale, v[i].norm());
                for (Vec3& q : v) q /= scale;
            }
            Vec3Array w = v;
            filter.apply(w);
            Real vfv = 0, vv = 0;
            for (Index i = 0; i < f.vertexCount(); ++i)
                vfv += f.masses()[i] * v[i].dot(w[i]), vv += f.masses()[i] * v[i].squaredNorm();
            EXPECT_GT(vfv / vv, -1e-3) << lambda << " trial " << trial;
        }
    }
}

TEST(VelocityFilter, LambdaOneGivesAtLeastAQuarterMoreDtAndAlgorithmTwoPredictsIt) {
    // Sec. 4.4.4.1: every experiment allowed at least 25 % more dt; sec. 4.4.3: Algorithm 2
    // predicts the filtered limit (here with the symplectic-Euler bound of stability.h).
    const int n = 10;
    const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
    const auto c = gridCorners(n, n);
    const Material mat = undamped();
    IntegratorSettings plain, filtered;
    filtered.filter = 1.0;
    EmpiricalOptions o;
    o.steps = 500;
    const Real e_plain = empiricalMaxDt(mesh, mat, {c[0], c[1]}, plain, o);
    const Real e_filtered = empiricalMaxDt(mesh, mat, {c[0], c[1]}, filtered, o);
    EXPECT_GE(e_filtered / e_plain, 1.25) << e_filtered << " vs " << e_plain;
    Cloth cloth(mesh, mat, {c[0], c[1]}, filtered);
    EXPECT_NEAR(cloth.predictedMaxDt(), e_filtered, 0.1 * e_filtered);
}

TEST(PowerMethod, MatchesDenseEigenSolveOnSmallMeshes) {
    for (int n : {4, 6, 9}) {
        const ClothMesh mesh = jitteredGrid(n);
        const Material mat = undamped();
        const auto corners = gridCorners(n, n);
        std::vector<char> pins(n * n, 0);
        pins[corners[0]] = pins[corners[1]] = 1;
        ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), pins, mat);
        const Real dense = denseLargestEigenvalue(f, mesh.rest);
        const Real power = largestEigenvalue(f, mesh.rest);
        EXPECT_NEAR(power, dense, 2e-3 * dense) << n;
        // The filtered k0 (Algorithm 2) is smaller: the filter damps the stiffest modes.
        EXPECT_LT(largestEigenvalue(f, mesh.rest, 1.0), power);
    }
}

TEST(PredictedDt, SymplecticEulerWithinTenPercentOfEmpirical) {
    const ClothMesh mesh = makeGrid(8, 8, 1, 1, Vec3::Zero());
    const auto c = gridCorners(8, 8);
    IntegratorSettings s;
    s.kind = IntegratorKind::SymplecticEuler;
    const Material mat = undamped();
    Cloth cloth(mesh, mat, {c[0], c[1]}, s);
    const Real predicted = cloth.predictedMaxDt();
    EmpiricalOptions o;
    o.steps = 600;
    const Real empirical = empiricalMaxDt(mesh, mat, {c[0], c[1]}, s, o);
    EXPECT_NEAR(predicted, empirical, 0.1 * empirical) << predicted << " vs " << empirical;
    EXPECT_NEAR(cloth.undampedBound(), 2 / std::sqrt(cloth.k0()), 1e-15);
}

TEST(PredictedDt, BoundsAndBoxerman) {
    EXPECT_DOUBLE_EQ(undampedBound(IntegratorKind::SymplecticEuler, 1e6), 2e-3);
    EXPECT_DOUBLE_EQ(undampedBound(IntegratorKind::RK4, 1e6), 2 * std::sqrt(2.0) * 1e-3);
    EXPECT_TRUE(std::isinf(undampedBound(IntegratorKind::BackwardEuler, 1e6)));
    EXPECT_TRUE(std::isinf(undampedBound(IntegratorKind::SymplecticEuler, 0)));
    const Real dt = boxermanMaxDt(1e6, 3.0);
    EXPECT_NEAR(dt * (dt * 1e6 + 2 * 3.0), 0.5, 1e-12);  // eq. 4.6 at equality
    EXPECT_TRUE(boxermanStable(0.99 * dt, 1e6, 3.0));
    EXPECT_FALSE(boxermanStable(1.01 * dt, 1e6, 3.0));
}

TEST(Stiffness, FromOneHundredToOneHundredMillion) {
    const auto c = gridCorners(8, 8);
    for (Real k : {1e2, 1e4, 1e6, 1e8}) {
        Material mat;
        mat.stretch = k, mat.shear = k / 10, mat.bend = k / 100;
        IntegratorSettings be;
        be.kind = IntegratorKind::BackwardEuler;
        be.solver = LinearSolverKind::Cholmod;
        Cloth implicit(makeGrid(8, 8, 1, 1, Vec3(0, 1, 0)), mat, {c[0], c[1]}, be);
        for (int n = 0; n < 50; ++n) ASSERT_TRUE(implicit.step(0.01, Vec3(0, -9.81, 0))) << k;
        EXPECT_LT(implicit.maxStrain(), 2.0) << k;  // bounded; stiff cloths barely stretch
        if (k >= 1e6) {
            EXPECT_LT(implicit.maxStrain(), 0.01) << k;
        }
        IntegratorSettings se;
        Cloth explicit_cloth(makeGrid(8, 8, 1, 1, Vec3(0, 1, 0)), mat, {c[0], c[1]}, se);
        const Real dt = 0.5 * explicit_cloth.predictedMaxDt();
        for (int n = 0; n < 200; ++n) ASSERT_TRUE(explicit_cloth.step(dt, Vec3(0, -9.81, 0))) << k;
    }
}

TEST(Extreme, TenTimesPastTheLimitExplicitFailsImplicitStaysBounded) {
    const auto c = gridCorners(8, 8);
    const Material mat;
    IntegratorSettings se;
    Cloth cloth(makeGrid(8, 8, 1, 1, Vec3::Zero()), mat, {c[0], c[1]}, se);
    const Real dt = 10 * cloth.predictedMaxDt();
    bool failed = false;
    for (int n = 0; n < 300 && !failed; ++n) failed = !cloth.step(dt, Vec3(0, -9.81, 0));
    EXPECT_TRUE(failed);
    for (const Vec3& p : cloth.positions()) EXPECT_TRUE(p.allFinite());  // the last good state
    IntegratorSettings be;
    be.kind = IntegratorKind::BackwardEuler;
    Cloth implicit(makeGrid(8, 8, 1, 1, Vec3::Zero()), mat, {c[0], c[1]}, be);
    for (int n = 0; n < 300; ++n) ASSERT_TRUE(implicit.step(dt, Vec3(0, -9.81, 0)));
    for (const Vec3& p : implicit.positions()) EXPECT_LT(p.norm(), 3.0);  // hangs, bounded
}

TEST(Extreme, EveryVertexPinned) {
    const ClothMesh mesh = makeGrid(4, 4, 1, 1, Vec3::Zero());
    std::vector<Index> all(16);
    for (Index i = 0; i < 16; ++i) all[i] = i;
    for (IntegratorKind kind :
         {IntegratorKind::SymplecticEuler, IntegratorKind::RK4, IntegratorKind::BackwardEuler}) {
        IntegratorSettings s;
        s.kind = kind;
        Cloth cloth(mesh, Material{}, all, s);
        for (int n = 0; n < 10; ++n) ASSERT_TRUE(cloth.step(0.01, Vec3(0, -9.81, 0)));
        EXPECT_EQ(cloth.positions(), mesh.rest);
        EXPECT_EQ(cloth.k0(), 0);
        EXPECT_TRUE(std::isinf(cloth.predictedMaxDt()));
    }
}

TEST(Extreme, ZeroRestLengthSpringsAndCollinearTriangles) {
    ClothMesh mesh;  // vertex 4 sits on vertex 0; triangle 1-2-5 is collinear
    mesh.rest = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0),
                 Vec3(0, 0, 1), Vec3(0, 0, 0), Vec3(1.5, 0, 0)};
    mesh.triangles = {{0, 1, 3}, {4, 3, 1}, {1, 2, 5}, {1, 3, 2}};
    for (IntegratorKind kind : {IntegratorKind::SymplecticEuler, IntegratorKind::BackwardEuler}) {
        IntegratorSettings s;
        s.kind = kind;
        Cloth cloth(mesh, Material{}, {3}, s);
        bool has_zero = false;
        for (const Spring& sp : cloth.springs()) has_zero |= sp.rest == 0;
        EXPECT_TRUE(has_zero);
        const Real dt = kind == IntegratorKind::BackwardEuler ? 0.01 : 0.2 * cloth.predictedMaxDt();
        for (int n = 0; n < 200; ++n)
            ASSERT_TRUE(cloth.step(dt, Vec3(0, -9.81, 0))) << toString(kind);
        for (const Vec3& p : cloth.positions()) EXPECT_TRUE(p.allFinite());
        EXPECT_TRUE(std::isfinite(cloth.maxStrain()));
    }
}

TEST(Extreme, MassRatioOfOneMillion) {
    // Heterogeneous mesh: one tiny triangle fan against big ones gives a 1e6 mass ratio.
    ClothMesh mesh;
    mesh.rest = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(1e-3, 0, 1e-3)};
    mesh.triangles = {{0, 1, 2}, {0, 3, 1}};
    Material mat;
    Cloth probe(mesh, mat, {1, 2}, IntegratorSettings{});
    const auto& m = probe.forceModel().masses();
    EXPECT_GT(*std::max_element(m.begin(), m.end()) / *std::min_element(m.begin(), m.end()), 1e3);
    // Exact 1e6 ratio from the force model directly: a light vertex between two heavy ones.
    ForceModel f({Spring{0, 1, 0.1, 1000, SpringKind::Structural},
                  Spring{1, 2, 0.1, 1000, SpringKind::Structural}},
                 {1.0, 1e-6, 1.0}, {}, undamped());
    const Real k0 = largestEigenvalue(f, {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.2, 0, 0)});
    EXPECT_NEAR(k0, 2 * 1000 / 1e-6, 0.01 * 2e9);  // the light vertex sets the limit
    IntegratorSettings be;
    be.kind = IntegratorKind::BackwardEuler;
    Cloth implicit(mesh, mat, {1, 2}, be);
    for (int n = 0; n < 100; ++n) ASSERT_TRUE(implicit.step(0.01, Vec3(0, -9.81, 0)));
    IntegratorSettings se;
    Cloth explicit_cloth(mesh, mat, {1, 2}, se);
    const Real dt = 0.5 * explicit_cloth.predictedMaxDt();
    for (int n = 0; n < 500; ++n) ASSERT_TRUE(explicit_cloth.step(dt, Vec3(0, -9.81, 0)));
}

TEST(Extreme, VertexLaunchedAtOneThousandMetresPerSecond) {
    const auto c = gridCorners(8, 8);
    for (IntegratorKind kind : {IntegratorKind::BackwardEuler, IntegratorKind::SymplecticEuler}) {
        IntegratorSettings s;
        s.kind = kind;
        Cloth cloth(makeGrid(8, 8, 1, 1, Vec3::Zero()), Material{}, {c[0], c[1]}, s);
        auto st = cloth.saveState();
        st.v[27] = Vec3(0, 1e3, 0);
        cloth.restoreState(st);
        const Real e0 = cloth.kineticEnergy() + cloth.potentialEnergy(Vec3::Zero());
        const Real dt = kind == IntegratorKind::BackwardEuler ? 1e-3 : 0.5 * cloth.predictedMaxDt();
        for (int n = 0; n < 300; ++n)
            ASSERT_TRUE(cloth.step(dt, Vec3::Zero())) << toString(kind) << " step " << n;
        // Projected damping only removes energy: never more than at launch.
        EXPECT_LE(cloth.kineticEnergy() + cloth.potentialEnergy(Vec3::Zero()), 1.001 * e0)
            << toString(kind);
        for (const Vec3& p : cloth.positions()) EXPECT_TRUE(p.allFinite());
    }
}

TEST(ClothObject, StateRoundTripAndErrorEstimate) {
    const auto c = gridCorners(8, 8);
    IntegratorSettings s;
    s.kind = IntegratorKind::BDF2;
    Cloth cloth(makeGrid(8, 8, 1, 1, Vec3::Zero()), Material{}, {c[0], c[1]}, s);
    for (int n = 0; n < 5; ++n) cloth.step(0.01, Vec3(0, -9.81, 0));
    const auto saved = cloth.saveState();
    const Real err = cloth.errorEstimate(0.01, Vec3(0, -9.81, 0));
    EXPECT_GT(err, 0);
    EXPECT_EQ(cloth.positions(), saved.x);  // not modified
    // Smaller dt, smaller error (first order at least).
    EXPECT_LT(cloth.errorEstimate(0.0025, Vec3(0, -9.81, 0)), err);
    cloth.step(0.01, Vec3(0, -9.81, 0));
    const Vec3Array after = cloth.positions();
    cloth.restoreState(saved);
    cloth.step(0.01, Vec3(0, -9.81, 0));
    EXPECT_EQ(cloth.positions(), after);  // history restored too: same BDF2 step
    EXPECT_THROW(Cloth(makeGrid(3, 3, 1, 1, Vec3::Zero()), Material{}, {9}, s), InputError);
    Material bad;
    bad.mass = -1;
    EXPECT_THROW(Cloth(makeGrid(3, 3, 1, 1, Vec3::Zero()), bad, {}, s), InputError);
}

TEST(ClothObject, DragForcePullsTheVertex) {
    IntegratorSettings s;
    s.kind = IntegratorKind::BackwardEuler;
    Cloth cloth(makeGrid(6, 6, 1, 1, Vec3::Zero()), Material{}, {}, s);
    cloth.setDragForce(14, Vec3(0, 0.5, 0), 50);
    for (int n = 0; n < 200; ++n) ASSERT_TRUE(cloth.step(0.01, Vec3::Zero()));
    EXPECT_GT(cloth.positions()[14].y(), 0.2);
    cloth.clearDrag();
    cloth.externalForces()[14] = Vec3(0, -1, 0);
    const Real y = cloth.positions()[14].y();
    for (int n = 0; n < 20; ++n) ASSERT_TRUE(cloth.step(0.01, Vec3::Zero()));
    EXPECT_LT(cloth.positions()[14].y(), y);
}

namespace {

struct StabilityCase {
    std::string name;
    ClothMesh mesh;
    Material material;
    std::vector<Index> pins;
};

// A sheet whose cells grow geometrically from one corner: lumped masses spread by ~1e3.
ClothMesh gradedGrid(int n, Real ratio) {
    ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
    const Real r = std::pow(ratio, 1.0 / (n - 2));
    std::vector<Real> coord(n, 0);
    for (int i = 1; i < n; ++i) coord[i] = coord[i - 1] + std::pow(r, i - 1);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            mesh.rest[i + n * j] = Vec3(coord[i] / coord[n - 1], 0, coord[j] / coord[n - 1]);
    return mesh;
}

std::vector<StabilityCase> stabilityCases() {
    // 7 x 7: the cases differ in what the step does, not in size (size is the tablecloth's
    // part, docs/cloth.md).
    const int n = 7;
    const ClothMesh sheet = makeGrid(n, n, 1, 1, Vec3::Zero());
    const auto c = gridCorners(n, n);
    const std::vector<Index> pins{c[0], c[1]};
    std::vector<StabilityCase> cases;
    cases.push_back({"undamped", sheet, undamped(), pins});
    for (auto [model, name] :
         {std::pair{DampingModel::Spring, "spring"}, std::pair{DampingModel::Point, "point"},
          std::pair{DampingModel::Projected, "projected"}})
        for (Real d : {0.05, 1.0}) {
            Material m = undamped();
            m.damping_model = model, m.damping = d;
            cases.push_back({std::string(name) + " " + std::to_string(d), sheet, m, pins});
        }
    cases.push_back({"graded 1e3", gradedGrid(n, 1e3), undamped(), pins});
    Material air = undamped();
    air.air_friction = 0.02;
    cases.push_back({"air friction", sheet, air, pins});
    return cases;
}

}  // namespace

TEST(PredictedDt, WithinTenPercentOfEmpiricalForEveryIntegratorDampingAndFilter) {
    long long predicted_steps = 0, empirical_trials = 0;
    for (const StabilityCase& sc : stabilityCases()) {
        for (IntegratorKind kind : {IntegratorKind::ForwardEuler, IntegratorKind::SymplecticEuler,
                                    IntegratorKind::Verlet, IntegratorKind::RK4})
            for (Real lambda : {0.0, 1.0}) {
                IntegratorSettings s;
                s.kind = kind, s.filter = lambda;
                Cloth cloth(sc.mesh, sc.material, sc.pins, s);
                const StepMapPrediction p =
                    predictMaxDt(cloth.forceModel(), s, cloth.positions(), cloth.velocities());
                EXPECT_EQ(p.dt_max, cloth.predictedMaxDt());
                predicted_steps += p.steps;
                const Real e = empiricalMaxDt(sc.mesh, sc.material, sc.pins, s);
                empirical_trials += 12;  // at least: a bracket of 64x bisected to 1 %
                const std::string what = sc.name + " " + std::string(toString(kind)) + " lambda " +
                                         std::to_string(lambda) + ": predicted " +
                                         std::to_string(p.dt_max) + " empirical " +
                                         std::to_string(e);
                EXPECT_NEAR(p.dt_max / e, 1.0, 0.10) << what;
            }
    }
    // Cheaper: fewer steps of the cloth than the bisection's trials take (1000 each).
    EXPECT_LT(predicted_steps * 5, empirical_trials * EmpiricalOptions{}.steps);
}

TEST(StepMap, ArnoldiRadiusMatchesTheDenseJacobian) {
    // 5 x 5 sheets: J formed column by column and solved densely, against Arnoldi, at dts
    // on both sides of the limits.
    const int n = 5;
    const ClothMesh sheet = makeGrid(n, n, 1, 1, Vec3::Zero());
    const auto c = gridCorners(n, n);
    Material damped = undamped();
    damped.damping_model = DampingModel::Spring, damped.damping = 1.0;
    for (const Material& mat : {undamped(), damped})
        for (IntegratorKind kind :
             {IntegratorKind::ForwardEuler, IntegratorKind::SymplecticEuler, IntegratorKind::RK4})
            for (Real lambda : {0.0, 1.0}) {
                IntegratorSettings s;
                s.kind = kind, s.filter = lambda;
                Cloth cloth(sheet, mat, {c[0], c[1]}, s);
                const Real limit = cloth.undampedBound();
                for (Real f : {0.3, 0.8, 1.2}) {
                    const Real dt = f * limit;
                    const Real a = stepMapRadius(cloth.forceModel(), s, dt, cloth.positions(),
                                                 cloth.velocities());
                    const Real d = denseStepMapRadius(cloth.forceModel(), s, dt, cloth.positions(),
                                                      cloth.velocities());
                    // Within the growth tolerance where it matters (above 1), else both <= 1 + tol.
                    if (d > 1 + 2e-3) {
                        EXPECT_NEAR(a, d, 1e-3 * d) << toString(kind) << " " << lambda << " " << f;
                    } else {
                        EXPECT_LE(a, 1 + 1.2e-3) << toString(kind) << " " << lambda << " " << f;
                    }
                }
            }
}

TEST(StepMap, UndampedForwardEulerGrowsAtEveryDt) {
    // rho = sqrt(1 + dt^2 k0) on an undamped cloth: no dt is stable, the bound comes from
    // damping alone; the prediction is the dt at which the growth reaches the tolerance.
    const int n = 5;
    const auto c = gridCorners(n, n);
    IntegratorSettings s;
    s.kind = IntegratorKind::ForwardEuler;
    Cloth cloth(makeGrid(n, n, 1, 1, Vec3::Zero()), undamped(), {c[0], c[1]}, s);
    const Real k0 = cloth.k0();
    for (Real dt : {1e-5, 1e-4, 1e-3}) {
        const Real d =
            denseStepMapRadius(cloth.forceModel(), s, dt, cloth.positions(), cloth.velocities());
        EXPECT_GT(d, 1) << dt;
        EXPECT_NEAR(d, std::sqrt(1 + dt * dt * k0), 1e-6 * d) << dt;
    }
    const Real tol = StepMapOptions{}.growth_tolerance;
    EXPECT_NEAR(cloth.predictedMaxDt(), std::sqrt((1 + tol) * (1 + tol) - 1) / std::sqrt(k0),
                0.02 * cloth.predictedMaxDt());
}

TEST(EmpiricalDt, RunsLongEnoughToSeeASpectralRadiusOfOnePointZeroOne) {
    // Forward Euler with damping, where the radius rises slowly past the limit: find the dt
    // at which the linearised step map (formed densely) has radius 1.01, and check that an
    // empirical trial there is unstable. At 400 steps it would need the growing modes to
    // hold 3.5e-3 of the energy; at the default 1000 steps 2.3e-8.
    const int n = 5;
    const auto c = gridCorners(n, n);
    for (DampingModel model : {DampingModel::Spring, DampingModel::Point}) {
        Material mat = undamped();
        mat.damping_model = model, mat.damping = 1.0;
        IntegratorSettings s;
        s.kind = IntegratorKind::ForwardEuler;
        const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
        Cloth cloth(mesh, mat, {c[0], c[1]}, s);
        const auto rho = [&](Real dt) {
            return denseStepMapRadius(cloth.forceModel(), s, dt, cloth.positions(),
                                      cloth.velocities());
        };
        Real lo = 0.5 * cloth.predictedMaxDt(), hi = 4 * cloth.predictedMaxDt();
        ASSERT_LT(rho(lo), 1.01);
        ASSERT_GT(rho(hi), 1.01);
        while (hi > 1.001 * lo) (rho(std::sqrt(lo * hi)) > 1.01 ? hi : lo) = std::sqrt(lo * hi);
        EXPECT_NEAR(rho(hi), 1.01, 2e-3);
        EXPECT_FALSE(empiricallyStable(mesh, mat, {c[0], c[1]}, s, hi)) << toString(model);
        EmpiricalOptions short_runs;
        short_runs.steps = 100;  // 1.01^200 = 7.3: a run this short misses it
        EXPECT_TRUE(empiricallyStable(mesh, mat, {c[0], c[1]}, s, hi, short_runs))
            << toString(model);
    }
}
