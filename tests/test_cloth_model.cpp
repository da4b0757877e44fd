// Cloth geometry, springs, masses, forces and Jacobians (thesis 9.2, eqs. 9.7-9.10).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "cloth/cloth_mesh.h"
#include "cloth/force_model.h"
#include "cloth/jacobian_assembly.h"
#include "cloth/springs.h"
#include "core/error.h"

using namespace tomato;
using namespace tomato::cloth;

TEST(ClothMesh, GridLayoutAndCorners) {
    const ClothMesh m = makeGrid(4, 3, 2.0, 1.0, Vec3(0, 1, 0));
    ASSERT_EQ(m.rest.size(), 12u);
    EXPECT_EQ(m.triangles.size(), 2u * 3 * 2);
    EXPECT_EQ(gridCorners(4, 3), (std::vector<Index>{0, 3, 8, 11}));
    EXPECT_TRUE(m.rest[0].isApprox(Vec3(-1, 1, -0.5)));
    EXPECT_TRUE(m.rest[11].isApprox(Vec3(1, 1, 0.5)));
    EXPECT_NEAR(m.rest[1].x() - m.rest[0].x(), 2.0 / 3, 1e-15);  // i along x
    EXPECT_NEAR(m.rest[4].z() - m.rest[0].z(), 0.5, 1e-15);      // j along z
    for (const Vec3& p : m.rest) EXPECT_EQ(p.y(), 1.0);
    EXPECT_THROW(makeGrid(1, 3, 1, 1, Vec3::Zero()), InputError);
    EXPECT_THROW(makeGrid(3, 3, 0, 1, Vec3::Zero()), InputError);
}

TEST(ClothMesh, LumpedMassesSumToTotalAndFollowArea) {
    const ClothMesh m = makeGrid(5, 5, 1, 1, Vec3::Zero());
    const auto mass = lumpedMasses(m, 0.2);
    Real sum = 0;
    for (Real x : mass) sum += x;
    EXPECT_NEAR(sum, 0.2, 1e-15);
    // An interior vertex touches 6 or 3 triangles of equal area, never less than a corner.
    EXPECT_GT(mass[12], mass[0]);
    EXPECT_THROW(lumpedMasses(m, 0), InputError);
}

TEST(ClothMesh, DegenerateTrianglesGiveFiniteMasses) {
    ClothMesh m;
    m.rest = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0)};
    m.triangles = {{0, 1, 2}, {0, 1, 3}};  // the first is collinear
    const auto mass = lumpedMasses(m, 1.0);
    Real sum = 0;
    for (Real x : mass) {
        EXPECT_GT(x, 0);
        sum += x;
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
    // Only-degenerate vertex 2 gets the mean share of the others.
    EXPECT_NEAR(mass[2], mass[0], 1e-15);
    ClothMesh all_flat;
    all_flat.rest = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
    all_flat.triangles = {{0, 1, 2}};
    for (Real x : lumpedMasses(all_flat, 3.0)) EXPECT_DOUBLE_EQ(x, 1.0);
    ClothMesh bad = m;
    bad.triangles.push_back({0, 1, 7});
    EXPECT_THROW(lumpedMasses(bad, 1.0), InputError);
}

TEST(Springs, GridTopologyCounts) {
    const int nx = 5, ny = 4;
    const auto springs = buildSprings(makeGrid(nx, ny, 1, 1, Vec3::Zero()), Material{});
    int structural = 0, shear = 0, bend = 0;
    for (const Spring& s : springs) {
        structural += s.kind == SpringKind::Structural;
        shear += s.kind == SpringKind::Shear;
        bend += s.kind == SpringKind::Bend;
        EXPECT_GT(s.rest, 0);
    }
    EXPECT_EQ(structural, (nx - 1) * ny + nx * (ny - 1));
    EXPECT_EQ(shear, 2 * (nx - 1) * (ny - 1));
    EXPECT_EQ(bend, (nx - 2) * ny + nx * (ny - 2));
}

TEST(Springs, MeshEdgesAndBendsAcrossInteriorEdges) {
    ClothMesh m;  // two triangles sharing edge 1-2: a quad 0-1-3-2
    m.rest = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 1)};
    m.triangles = {{0, 1, 2}, {1, 3, 2}};
    const auto springs = buildSprings(m, Material{});
    ASSERT_EQ(springs.size(), 6u);  // 5 edges + 1 bend 0-3
    int bends = 0;
    for (const Spring& s : springs)
        if (s.kind == SpringKind::Bend) {
            ++bends;
            EXPECT_TRUE((s.i == 0 && s.j == 3) || (s.i == 3 && s.j == 0));
            EXPECT_NEAR(s.rest, std::sqrt(2.0), 1e-15);
        }
    EXPECT_EQ(bends, 1);
}

namespace {

struct Fixture {
    ClothMesh mesh;
    std::unique_ptr<ForceModel> forces;
    Vec3Array x, v;
};

Fixture makeFixture(DampingModel dm, unsigned seed, bool pin = false) {
    Fixture f;
    f.mesh = makeGrid(4, 4, 1, 1, Vec3::Zero());
    Material mat;
    mat.damping_model = dm;
    mat.damping = 0.7;
    mat.air_friction = 0.3;
    mat.wind = Vec3(1, 0, 0.5);
    std::vector<char> pinned(16, 0);
    if (pin) pinned[0] = pinned[3] = 1;
    f.forces = std::make_unique<ForceModel>(buildSprings(f.mesh, mat),
                                            lumpedMasses(f.mesh, mat.mass), pinned, mat);
    f.forces->setGravity(Vec3(0, -9.81, 0));
    f.forces->setDragForce(5, Vec3(0.1, 0.2, 0.3), 40);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<Real> u(-1, 1);
    f.x = f.mesh.rest;
    f.v.assign(16, Vec3::Zero());
    // Stretch some springs, compress others: exercises both signs of (1 - L/l).
    for (auto& p : f.x) p += 0.08 * Vec3(u(rng), u(rng), u(rng));
    for (auto& q : f.v) q = Vec3(u(rng), u(rng), u(rng));
    for (auto& e : f.forces->externalForces()) e = Vec3(u(rng), u(rng), u(rng));
    return f;
}

Eigen::MatrixXd finiteDifference(const ForceModel& fm, const Vec3Array& x, const Vec3Array& v,
                                 bool wrt_x) {
    const Index n = fm.vertexCount();
    Eigen::MatrixXd J(3 * n, 3 * n);
    const Real h = 1e-6;
    Vec3Array fp, fmn;
    for (Index c = 0; c < 3 * n; ++c) {
        Vec3Array xp = x, xm = x, vp = v, vm = v;
        (wrt_x ? xp : vp)[c / 3][c % 3] += h;
        (wrt_x ? xm : vm)[c / 3][c % 3] -= h;
        fm.computeForces(xp, vp, fp);
        fm.computeForces(xm, vm, fmn);
        for (Index r = 0; r < 3 * n; ++r)
            J(r, c) = (fp[r / 3][r % 3] - fmn[r / 3][r % 3]) / (2 * h);
    }
    return J;
}

}  // namespace

class JacobianTest : public ::testing::TestWithParam<DampingModel> {};

TEST_P(JacobianTest, ExactJacobiansMatchFiniteDifferences) {
    Fixture f = makeFixture(GetParam(), 7);
    JacobianAssembly J(*f.forces);
    J.fill(f.x, f.v, 0, 0, 1, JacobianMode::Exact, false);
    const Eigen::MatrixXd dfdx = Eigen::MatrixXd(J.matrix());
    J.fill(f.x, f.v, 0, 1, 0, JacobianMode::Exact, false);
    const Eigen::MatrixXd dfdv = Eigen::MatrixXd(J.matrix());
    const Eigen::MatrixXd fdx = finiteDifference(*f.forces, f.x, f.v, true);
    const Eigen::MatrixXd fdv = finiteDifference(*f.forces, f.x, f.v, false);
    EXPECT_LT((dfdx - fdx).cwiseAbs().maxCoeff(), 1e-6 * fdx.cwiseAbs().maxCoeff());
    EXPECT_LT((dfdv - fdv).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, fdv.cwiseAbs().maxCoeff()));
    // The combination a M + b dfdv + c dfdx is assembled into the same pattern.
    J.fill(f.x, f.v, 2, -0.1, -0.01, JacobianMode::Exact, false);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(48, 48);
    for (Index i = 0; i < 48; ++i) M(i, i) = f.forces->masses()[i / 3];
    EXPECT_LT(
        (Eigen::MatrixXd(J.matrix()) - (2 * M - 0.1 * dfdv - 0.01 * dfdx)).cwiseAbs().maxCoeff(),
        1e-9);
    // Position-Jacobian product agrees with the assembled matrix.
    Vec3Array w(16), jw;
    for (Index i = 0; i < 16; ++i) w[i] = Vec3(i, 1 - i, 0.5 * i);
    J.fill(f.x, f.v, 0, 0, 1, JacobianMode::Exact, false);
    J.applyPositionJacobian(w, jw);
    Eigen::VectorXd wv(48);
    for (Index i = 0; i < 16; ++i) wv.segment<3>(3 * i) = w[i];
    const Eigen::VectorXd ref = dfdx * wv;
    for (Index i = 0; i < 16; ++i)
        EXPECT_LT((jw[i] - ref.segment<3>(3 * i)).norm(), 1e-9 * (1 + ref.norm()));
}

INSTANTIATE_TEST_SUITE_P(AllDampingModels, JacobianTest,
                         ::testing::Values(DampingModel::None, DampingModel::Spring,
                                           DampingModel::Point, DampingModel::Projected));

TEST(Jacobian, DefiniteModeIsSymmetricPositiveDefiniteSystem) {
    Fixture f = makeFixture(DampingModel::Projected, 3, true);
    JacobianAssembly J(*f.forces);
    const Real h = 0.01;
    J.fill(f.x, f.v, 1, -h, -h * h, JacobianMode::Definite, true);
    const Eigen::MatrixXd A = Eigen::MatrixXd(J.matrix());
    EXPECT_LT((A - A.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0);
    // Pinned rows and columns are identity.
    for (Index c = 0; c < 48; ++c) {
        EXPECT_EQ(A(0, c), c == 0 ? 1.0 : 0.0);
        EXPECT_EQ(A(c, 10), c == 10 ? 1.0 : 0.0);
    }
}

TEST(Forces, InternalForcesSumToZero) {
    for (DampingModel dm : {DampingModel::Spring, DampingModel::Projected, DampingModel::None}) {
        Fixture f = makeFixture(dm, 11);
        Vec3Array fi;
        f.forces->computeInternalForces(f.x, f.v, fi);
        Vec3 sum = Vec3::Zero();
        Real scale = 0;
        for (const Vec3& q : fi) sum += q, scale += q.norm();
        EXPECT_GT(scale, 1);
        EXPECT_LT(sum.norm(), 1e-12 * scale);
    }
}

TEST(Forces, SpringForceIsEquationNine7) {
    Material mat;
    mat.damping_model = DampingModel::None;
    ForceModel fm({Spring{0, 1, 1.0, 100.0, SpringKind::Structural}}, {1.0, 1.0}, {}, mat);
    Vec3Array x = {Vec3(0, 0, 0), Vec3(0, 1.5, 0)}, v(2, Vec3::Zero()), f;
    fm.computeForces(x, v, f);
    EXPECT_TRUE(f[0].isApprox(Vec3(0, 50, 0)));  // k (l - L) towards j
    EXPECT_TRUE(f[1].isApprox(Vec3(0, -50, 0)));
    EXPECT_NEAR(fm.springEnergy(x), 0.5 * 100 * 0.25, 1e-12);
}

TEST(Forces, GravityAirFrictionWindAndDrag) {
    Material mat;
    mat.damping_model = DampingModel::None;
    mat.air_friction = 2.0;
    mat.wind = Vec3(3, 0, 0);
    ForceModel fm({}, {0.5}, {}, mat);
    fm.setGravity(Vec3(0, -10, 0));
    fm.setDragForce(0, Vec3(1, 0, 0), 4);
    fm.externalForces()[0] = Vec3(0, 0, 7);
    Vec3Array x = {Vec3::Zero()}, v = {Vec3(1, 0, 0)}, f;
    fm.computeForces(x, v, f);
    // gravity (0,-5,0) + air -2 (v - w) = (4,0,0) + drag 4 (1,0,0) + external (0,0,7)
    EXPECT_TRUE(f[0].isApprox(Vec3(8, -5, 7)));
    fm.clearDrag();
    fm.computeForces(x, v, f);
    EXPECT_TRUE(f[0].isApprox(Vec3(4, -5, 7)));
}

TEST(Forces, ZeroRestLengthAndCollapsedSpringsStayFinite) {
    Material mat;
    mat.damping_model = DampingModel::Projected;
    ForceModel fm({Spring{0, 1, 0.0, 100.0, SpringKind::Structural},
                   Spring{1, 2, 1.0, 100.0, SpringKind::Structural}},
                  {1.0, 1.0, 1.0}, {}, mat);
    // Vertex 1 and 2 coincide (collapsed spring with L = 1), 0 and 1 coincide too (L = 0).
    Vec3Array x(3, Vec3(0.3, 0.3, 0.3)), v = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, f;
    fm.computeForces(x, v, f);
    for (const Vec3& q : f) EXPECT_TRUE(q.allFinite());
    JacobianAssembly J(fm);
    for (JacobianMode mode : {JacobianMode::Exact, JacobianMode::Definite}) {
        J.fill(x, v, 1, -0.01, -1e-4, mode, false);
        EXPECT_TRUE(Eigen::MatrixXd(J.matrix()).allFinite());
    }
    // L = 0 is an ordinary linear spring: f_0 = k (x_1 - x_0).
    x[1] = Vec3(0.3, 0.5, 0.3);
    fm.computeInternalForces(x, Vec3Array(3, Vec3::Zero()), f);
    EXPECT_NEAR(f[0].y(), 20, 1e-12);  // spring 1-2 does not touch vertex 0
}
