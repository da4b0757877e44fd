// Aggregation-multigrid preconditioned CG (cloth/multigrid.h): hierarchy on grids and
// meshes, the same implicit step as CHOLMOD, and convergence on a stiff, light sheet where
// Jacobi-CG needs many times more iterations.
#include <gtest/gtest.h>

#include <cstdio>

#include "cloth/cloth.h"
#include "cloth/implicit_integrators.h"
#include "cloth/multigrid.h"
#include "cloth/springs.h"

using namespace tomato;
using namespace tomato::cloth;

namespace {

const Vec3 kGravity(0, -9.81, 0);

// N x N sheet, k = 1000 / L0 on every spring (the stiff benchmark case), 0.2 kg, two corners
// pinned. grid = false gives the same triangles as an imported mesh (mesh springs).
ForceModel stiffSheet(int n, bool grid = true) {
    Material mat;
    mat.stretch = mat.shear = mat.bend = 1000 * (n - 1);
    ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
    if (!grid) mesh.grid_nx = mesh.grid_ny = 0;
    const auto c = gridCorners(n, n);
    std::vector<char> pins(n * n, 0);
    pins[c[0]] = pins[c[1]] = 1;
    ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), pins, mat);
    f.setGravity(kGravity);
    return f;
}

ClothState flat(int n) {
    ClothState s;
    s.x = makeGrid(n, n, 1, 1, Vec3::Zero()).rest;
    s.v.assign(n * n, Vec3::Zero());
    return s;
}

}  // namespace

TEST(Multigrid, HierarchyCoarsensGridsAndMeshesByAboutFour) {
    for (bool grid : {true, false}) {
        const ForceModel f = stiffSheet(72, grid);
        AggregationMultigrid mg(f);
        ASSERT_GE(mg.levels(), 2) << grid;
        for (int l = 1; l < mg.levels(); ++l) {
            EXPECT_LE(mg.levelVertices(l), mg.levelVertices(l - 1) * 0.3) << grid;
            EXPECT_GE(mg.levelVertices(l), mg.levelVertices(l - 1) / 5) << grid;
        }
        EXPECT_LE(mg.levelVertices(mg.levels() - 1), AggregationMultigrid::kCoarseVertices);
    }
}

TEST(Multigrid, PreconditionerIsSymmetricPositiveDefinite) {
    // z = B r with the V-cycle B: <B r1, r2> = <r1, B r2> and <B r, r> > 0.
    const int n = 40;
    const ForceModel f = stiffSheet(n);
    JacobianAssembly J(f);
    ClothState s = flat(n);
    J.fill(s.x, s.v, 1, -0.01, -1e-4, JacobianMode::Definite, true);
    AggregationMultigrid mg(f);
    ASSERT_TRUE(mg.update(J.matrix()));
    ASSERT_GE(mg.levels(), 2);
    const VectorX r1 = VectorX::Random(3 * n * n), r2 = VectorX::Random(3 * n * n);
    VectorX z1, z2;
    mg.apply(r1, z1);
    mg.apply(r2, z2);
    // Symmetric up to the single-precision blocks of the V-cycle products.
    EXPECT_NEAR(z1.dot(r2), r1.dot(z2), 1e-5 * std::sqrt(z1.dot(r1) * z2.dot(r2)));
    EXPECT_GT(z1.dot(r1), 0);
    EXPECT_GT(z2.dot(r2), 0);
    VectorX y, ye = J.matrix() * r1;
    mg.multiply(r1, y);
    EXPECT_LT((y - ye).norm(), 1e-12 * ye.norm());
}

TEST(Multigrid, SameImplicitStepsAsCholmod) {
    for (bool grid : {true, false}) {
        const int n = 40;  // 1600 vertices: two levels
        const ForceModel f = stiffSheet(n, grid);
        for (IntegratorKind kind : {IntegratorKind::BackwardEuler, IntegratorKind::BDF2}) {
            auto mg = makeImplicitIntegrator(kind, f, makeMultigridCgSolver(f, 1e-13, 500));
            auto chol = makeImplicitIntegrator(kind, f, makeCholmodSolver());
            ClothState a = flat(n), b = flat(n);
            for (int k = 0; k < 4; ++k) {
                mg->step(a, f, 0.01);
                chol->step(b, f, 0.01);
                ASSERT_TRUE(mg->lastSolveSucceeded() && chol->lastSolveSucceeded());
                EXPECT_LT(mg->lastIterations(), 500);  // converged, not capped
            }
            Real dx = 0, dv = 0, vmax = 0;
            for (Index i = 0; i < n * n; ++i) {
                dx = std::max(dx, (a.x[i] - b.x[i]).norm());
                dv = std::max(dv, (a.v[i] - b.v[i]).norm());
                vmax = std::max(vmax, b.v[i].norm());
            }
            EXPECT_GT(vmax, 0.05);  // the sheet moved
            EXPECT_LT(dx, 1e-8) << "grid " << grid;
            EXPECT_LT(dv, 1e-8) << "grid " << grid;
        }
    }
}

TEST(Multigrid, ConvergesOnTheStiffLightSheetWhereJacobiCgCrawls) {
    const int n = 48;
    const ForceModel f = stiffSheet(n);
    auto mg = makeImplicitIntegrator(IntegratorKind::BackwardEuler, f,
                                     makeMultigridCgSolver(f, 1e-6, 400));
    auto cg = makeImplicitIntegrator(IntegratorKind::BackwardEuler, f, makeCgSolver(1e-6, 600));
    ClothState a = flat(n), b = flat(n);
    int mg_iterations = 0, cg_iterations = 0;
    for (int k = 0; k < 2; ++k) {
        mg->step(a, f, 0.01);
        cg->step(b, f, 0.01);
        ASSERT_TRUE(mg->lastSolveSucceeded());
        mg_iterations += mg->lastIterations(), cg_iterations += cg->lastIterations();
        EXPECT_LT(mg->lastIterations(), 60);
    }
    EXPECT_LT(4 * mg_iterations, cg_iterations) << mg_iterations << " against " << cg_iterations;
    std::printf("multigrid %d, jacobi %d CG iterations over 2 steps\n", mg_iterations,
                cg_iterations);
    for (const Vec3& v : a.v) EXPECT_TRUE(v.allFinite());
}

TEST(Multigrid, SelectedFromTheSettingsThroughCloth) {
    IntegratorSettings s;
    s.kind = IntegratorKind::BackwardEuler;
    s.solver = LinearSolverKind::Multigrid;
    EXPECT_EQ(toString(s.solver), "multigrid");
    const auto c = gridCorners(40, 40);
    Cloth cloth(makeGrid(40, 40, 1, 1, Vec3::Zero()), Material{}, {c[0], c[1]}, s);
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(cloth.step(0.01, kGravity));
    EXPECT_GT(cloth.lastSolverIterations(), 0);
    EXPECT_LT(cloth.positions()[20 * 40 + 20].y(), -0.01);  // it falls
}
