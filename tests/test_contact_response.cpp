// The contact response (contact/contact_solver.h; thesis sec. 6.2.2, 6.3): momentum kept
// between a particle and a free membrane, the elastic case of eq. 6.12, friction, the
// particle kept on its side, a shared edge (fig. 6.3), many particles on one triangle,
// and the same bits for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "contact/contact_solver.h"
#include "contact/leak_check.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace tomato::contact {
namespace {

// One triangle in the plane y = 0 (normal +y), free vertices of mass 1.
struct OneTriangle {
    Vec3Array x{Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 0)};
    Vec3Array x_end = x;
    std::vector<std::array<Index, 3>> tris{{0, 1, 2}};
    std::vector<Real> inv_mass{1, 1, 1};
    Vec3Array impulses = Vec3Array(3, Vec3::Zero());
    Membrane membrane(Real mu_s = 0, Real mu_d = 0) {
        Membrane m;
        m.x_start = &x;
        m.x_end = &x_end;
        m.triangles = &tris;
        m.inverse_masses = &inv_mass;
        m.impulses = &impulses;
        m.static_friction = mu_s, m.dynamic_friction = mu_d;
        return m;
    }
    Vec3 momentumChange() const { return impulses[0] + impulses[1] + impulses[2]; }
};

std::vector<spatial::CandidatePair> allPairs(Index points, Index triangles) {
    std::vector<spatial::CandidatePair> out;
    for (Index i = 0; i < points; ++i)
        for (Index t = 0; t < triangles; ++t) out.push_back({i, t});
    return out;
}

TEST(ContactResponse, FrictionlessImpactOnAFreeTriangleKeepsMomentum) {
    for (Real restitution : {0.0, 0.5, 1.0}) {
        SCOPED_TRACE(restitution);
        OneTriangle tri;
        ContactSettings s;
        s.restitution = restitution;
        ContactSolver solver(s);
        solver.setMembranes({tri.membrane()});
        const Real h = 0.01, m = 0.3;
        const Vec3 v0(0.4, -20, 0.2);
        Vec3Array x0{Vec3(0.2, 0.1, 0.3)}, x1{x0[0] + h * v0}, v{v0};
        ParticlePaths p{&x0, &x1, &v, m};
        EXPECT_EQ(solver.resolve(p, allPairs(1, 1), h), 1);
        // Total momentum of particle and membrane unchanged.
        const Vec3 total_before = m * v0;
        const Vec3 total_after = m * v[0] + tri.momentumChange();
        EXPECT_NEAR((total_after - total_before).norm(), 0, 1e-12);
        // Frictionless: the tangential velocity is untouched.
        EXPECT_DOUBLE_EQ(v[0].x(), v0.x());
        EXPECT_DOUBLE_EQ(v[0].z(), v0.z());
        // The particle is left on the side it came from, on the triangle.
        EXPECT_GT(x1[0].y(), 0);
        EXPECT_LT(x1[0].y(), 1e-4);
        // The triangle point (barycentric weights of the hit) and the particle separate
        // at `restitution` times the approach speed; with 1 the energy is kept (eq. 6.12).
        const Vec3 hit = x1[0];
        const Real wa = 1 - hit.x() - hit.z(), wb = hit.z(), wc = hit.x();
        const Vec3 v_point = wa * tri.impulses[0] + wb * tri.impulses[1] + wc * tri.impulses[2];
        const Real v_rel_after = v[0].y() - v_point.y();
        EXPECT_NEAR(v_rel_after, -restitution * v0.y(), 1e-9);
        if (restitution == 1) {
            const Real e0 = 0.5 * m * v0.squaredNorm();
            Real e1 = 0.5 * m * v[0].squaredNorm();
            for (const Vec3& i : tri.impulses) e1 += 0.5 * i.squaredNorm();  // unit masses
            EXPECT_NEAR(e1, e0, 1e-9 * e0);
        }
    }
}

TEST(ContactResponse, ObstaclesAreImmovableAndFrictionSlowsTheSlide) {
    Vec3Array x{Vec3(-1, 0, -1), Vec3(-1, 0, 1), Vec3(1, 0, -1)};
    std::vector<std::array<Index, 3>> tris{{0, 1, 2}};
    const Real h = 0.01, m = 0.1;
    const Vec3 v0(1, -2, 0);
    for (Real mu : {0.0, 0.1, 1.0}) {
        SCOPED_TRACE(mu);
        Membrane wall;
        wall.x_start = wall.x_end = &x;
        wall.triangles = &tris;
        wall.static_friction = wall.dynamic_friction = mu;
        ContactSolver solver;
        solver.setMembranes({wall});
        Vec3Array x0{Vec3(-0.5, 0.01, -0.5)}, x1{x0[0] + h * v0}, v{v0};
        ParticlePaths p{&x0, &x1, &v, m};
        ASSERT_EQ(solver.resolve(p, allPairs(1, 1), h), 1);
        EXPECT_NEAR(v[0].y(), 0, 1e-12);  // inelastic on an immovable wall
        // Coulomb: the slide loses mu times the normal speed change (2 m/s), at most all.
        EXPECT_NEAR(v[0].x(), std::max<Real>(0, 1 - mu * 2), 1e-12);
        EXPECT_GT(x1[0].y(), 0);
    }
}

TEST(ContactResponse, ParticleHittingASharedEdgeUsesTheAveragedNormal) {
    // A valley: two triangles meeting on the z axis, each tilted 45 degrees. A particle
    // falling straight onto the crease meets both at the same time; the averaged normal
    // is +y, so it stops without being pushed sideways, above both planes.
    Vec3Array x{Vec3(0, 0, -1), Vec3(0, 0, 1),  Vec3(-1, 1, -1),
                Vec3(-1, 1, 1), Vec3(1, 1, -1), Vec3(1, 1, 1)};
    std::vector<std::array<Index, 3>> tris{{0, 2, 1}, {2, 3, 1}, {0, 1, 4}, {1, 5, 4}};
    Membrane valley;
    valley.x_start = valley.x_end = &x;
    valley.triangles = &tris;
    ContactSolver solver;
    solver.setMembranes({valley});
    const Real h = 0.01;
    const Vec3 v0(0, -5, 0);
    Vec3Array x0{Vec3(0, 0.02, 0)}, x1{x0[0] + h * v0}, v{v0};
    ParticlePaths p{&x0, &x1, &v, 1.0};
    EXPECT_GE(solver.resolve(p, allPairs(1, 4), h), 1);
    EXPECT_NEAR(v[0].x(), 0, 1e-9);
    EXPECT_NEAR(v[0].y(), 0, 1e-9);
    EXPECT_GE(x1[0].y(), std::abs(x1[0].x()));  // above both planes y = |x|
}

TEST(ContactResponse, ManyParticlesOnOneTriangleAllPassTheirMomentum) {
    OneTriangle tri;
    ContactSolver solver;
    solver.setMembranes({tri.membrane()});
    const Real h = 0.005, m = 0.01;
    std::mt19937 rng(7);
    std::uniform_real_distribution<Real> u(0.05, 0.45);
    Vec3Array x0, x1, v;
    Vec3 before = Vec3::Zero();
    for (int i = 0; i < 50; ++i) {
        const Vec3 vi(u(rng) - 0.25, -1 - u(rng), u(rng) - 0.25);
        x0.push_back(Vec3(u(rng), 0.004, u(rng)));
        x1.push_back(x0.back() + h * vi);
        v.push_back(vi);
        before += m * vi;
    }
    ParticlePaths p{&x0, &x1, &v, m};
    EXPECT_EQ(solver.resolve(p, allPairs(50, 1), h), 50);
    Vec3 after = tri.momentumChange();
    for (const Vec3& vi : v) after += m * vi;
    EXPECT_NEAR((after - before).norm(), 0, 1e-12);
    for (const Vec3& xi : x1) EXPECT_GT(xi.y(), 0);
}

TEST(ContactResponse, PinnedVerticesTakeNoMomentum) {
    OneTriangle tri;
    tri.inv_mass = {0, 0, 0};
    ContactSolver solver;
    solver.setMembranes({tri.membrane()});
    const Real h = 0.01;
    Vec3Array x0{Vec3(0.2, 0.01, 0.2)}, x1{Vec3(0.2, -0.03, 0.2)}, v{Vec3(0, -4, 0)};
    ParticlePaths p{&x0, &x1, &v, 1.0};
    EXPECT_EQ(solver.resolve(p, allPairs(1, 1), h), 1);
    EXPECT_NEAR(v[0].y(), 0, 1e-12);  // the particle stops as on a wall
}

// A moving cloth patch (random motion of its vertices) and a cloud of particles crossing
// it: every particle that hit is left on its side (the leak check finds none), and the
// result is the same, bit for bit, with one and two threads.
TEST(ContactResponse, MovingPatchNoLeaksAndSameBitsForOneAndTwoThreads) {
    const int n = 8;
    Vec3Array xs, xe;
    std::vector<std::array<Index, 3>> tris;
    std::mt19937 rng(3);
    std::uniform_real_distribution<Real> jitter(-0.004, 0.004);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            xs.push_back(Vec3(Real(i) / n, 0.5, Real(j) / n));
            xe.push_back(xs.back() + Vec3(jitter(rng), -0.01 + jitter(rng), jitter(rng)));
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = j * (n + 1) + i;
            tris.push_back({a, a + n + 1, a + 1});
            tris.push_back({a + 1, a + n + 1, a + n + 2});
        }
    std::vector<Real> inv(xs.size(), 10.0);
    Vec3Array x0, x1_init, v_init;
    std::uniform_real_distribution<Real> u(0.02, 0.98), speed(0.5, 8);
    const Real h = 0.005;
    for (int k = 0; k < 2000; ++k) {
        const bool above = k % 2 == 0;
        const Vec3 p(u(rng), above ? 0.5 + 0.03 * u(rng) : 0.5 - 0.03 * u(rng), u(rng));
        const Vec3 vel(speed(rng) - 4, (above ? -1 : 1) * speed(rng), speed(rng) - 4);
        x0.push_back(p);
        x1_init.push_back(p + h * vel);
        v_init.push_back(vel);
    }
    auto run = [&](int threads, Vec3Array& x1, Vec3Array& v, Vec3Array& imp) {
#ifdef _OPENMP
        omp_set_num_threads(threads);
#else
        (void)threads;
#endif
        x1 = x1_init, v = v_init;
        imp.assign(xs.size(), Vec3::Zero());
        Membrane m;
        m.x_start = &xs, m.x_end = &xe, m.triangles = &tris, m.inverse_masses = &inv;
        m.impulses = &imp;
        ContactSolver solver;
        solver.setMembranes({m});
        ParticlePaths p{&x0, &x1, &v, 0.001};
        const long long hits = solver.resolve(p, allPairs(Index(x0.size()), Index(tris.size())), h);
        LeakCheck check;
        const long long leaks = check.count(x0, x1, solver.membranes());
        return std::pair(hits, leaks);
    };
    Vec3Array x1a, va, ia, x1b, vb, ib;
    const auto [hits1, leaks1] = run(1, x1a, va, ia);
    const auto [hits2, leaks2] = run(2, x1b, vb, ib);
    EXPECT_GT(hits1, 500);
    EXPECT_EQ(leaks1, 0);
    EXPECT_EQ(hits1, hits2);
    EXPECT_EQ(leaks2, 0);
    for (std::size_t i = 0; i < x0.size(); ++i) {
        EXPECT_EQ(x1a[i], x1b[i]);
        EXPECT_EQ(va[i], vb[i]);
    }
    for (std::size_t i = 0; i < xs.size(); ++i) EXPECT_EQ(ia[i], ib[i]);
    // Without the response the same paths leak: the check sees crossings.
    Membrane m;
    m.x_start = &xs, m.x_end = &xe, m.triangles = &tris;
    LeakCheck check;
    EXPECT_GT(check.count(x0, x1_init, {m}), 500);
}

}  // namespace
}  // namespace tomato::contact
