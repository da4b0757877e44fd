// The SPH solvers' pair loops (DFSPH and WCSPH): every version this processor runs (AVX-512 where
// present) against the portable one, on lists whose lengths are not multiples of eight, with
// boundary entries, a coincident pair and unequal masses; then whole DFSPH runs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fluid/dfsph_pair_loops.h"
#include "fluid/dfsph_solver.h"
#include "fluid/kernels.h"
#include "fluid/sph_pair_loops.h"
#include "fluid/sph_solver.h"
#include "fluid/walls.h"

namespace tomato::fluid {
namespace {

struct Cloud {
    Index n = 0;
    std::vector<Real> x, v, mass, warm, rho;
    std::vector<float> kr;
    std::vector<Index> offsets, idx;
};

// A jittered 7^3 lattice (spacing 1, h = 2), particle 1 on top of particle 0, and
// boundary entries (j >= n) inserted into every fifth list.
Cloud makeCloud() {
    Cloud c;
    std::mt19937 rng(7);
    std::uniform_real_distribution<Real> u(-0.2, 0.2);
    for (int k = 0; k < 7; ++k)
        for (int j = 0; j < 7; ++j)
            for (int i = 0; i < 7; ++i) {
                c.x.insert(c.x.end(), {i + u(rng), j + u(rng), k + u(rng)});
                c.v.insert(c.v.end(), {u(rng), u(rng), u(rng)});
                c.mass.push_back(1 + u(rng));
                c.warm.push_back(10 * u(rng));
                c.rho.push_back(1 + 0.1 * u(rng));
                c.kr.push_back(float(u(rng)));
            }
    c.x[3] = c.x[0], c.x[4] = c.x[1], c.x[5] = c.x[2];
    c.n = Index(c.mass.size());
    c.offsets.push_back(0);
    for (Index i = 0; i < c.n; ++i) {
        for (Index j = 0; j < c.n; ++j) {
            const Real dx = c.x[3 * i] - c.x[3 * j], dy = c.x[3 * i + 1] - c.x[3 * j + 1],
                       dz = c.x[3 * i + 2] - c.x[3 * j + 2];
            if (dx * dx + dy * dy + dz * dz <= 4) c.idx.push_back(j);
            if (i % 5 == 0 && j == 3) c.idx.push_back(c.n + 2);  // a boundary sample mid-list
        }
        c.offsets.push_back(Index(c.idx.size()));
    }
    return c;
}

void expectNear(Real a, Real b, const char* what) {
    EXPECT_NEAR(a, b, 1e-11 * (1 + std::abs(b))) << what;
}

TEST(FluidPairLoops, EveryVersionMatchesThePortableOne) {
    const std::vector<DfsphPairLoops> loops = dfsphPairLoops();
    ASSERT_STREQ(loops.front().name, "portable");
    if (loops.size() == 1) GTEST_SKIP() << "this processor runs only the portable loops";
    Cloud c = makeCloud();
    const CubicSplineKernel W(2.0);
    const SplineConstants k = splineConstants(W);
    const std::size_t m = c.idx.size();
    std::vector<DfsphPair> rec0(m), rec1(m);
    std::vector<float> w0(m), w1(m);
    int lengths_off_eight = 0;
    for (std::size_t v = 1; v < loops.size(); ++v) {
        SCOPED_TRACE(loops[v].name);
        for (Index i = 0; i < c.n; ++i) {
            const Index b = c.offsets[i], e = c.offsets[i + 1];
            lengths_off_eight += (e - b) % 8 != 0;
            const DensitySums s0 =
                loops[0].density(i, c.n, c.idx.data(), b, e, c.x.data(), c.mass.data(),
                                 c.warm.data(), k, rec0.data(), w0.data());
            const DensitySums s1 =
                loops[v].density(i, c.n, c.idx.data(), b, e, c.x.data(), c.mass.data(),
                                 c.warm.data(), k, rec1.data(), w1.data());
            ASSERT_EQ(s0.boundary, s1.boundary) << "particle " << i;
            EXPECT_EQ(s0.boundary, i % 5 == 0);
            // Same operations per pair: the records are the same floats.
            for (Index e2 = b; e2 < e; ++e2) {
                ASSERT_EQ(rec0[e2].x, rec1[e2].x) << "entry " << e2;
                ASSERT_EQ(rec0[e2].y, rec1[e2].y);
                ASSERT_EQ(rec0[e2].z, rec1[e2].z);
                ASSERT_EQ(rec0[e2].j, rec1[e2].j);
                ASSERT_EQ(w0[e2], w1[e2]);
            }
            expectNear(s1.rho, s0.rho, "rho"), expectNear(s1.sw, s0.sw, "sw"),
                expectNear(s1.sq, s0.sq, "sq");
            expectNear(s1.gx, s0.gx, "gx"), expectNear(s1.gy, s0.gy, "gy"),
                expectNear(s1.gz, s0.gz, "gz");
            EXPECT_GT(s0.rho, c.mass[i] * W.W(0));  // neighbours were summed
        }
        for (Index i = 0; i < c.n; ++i) {
            const Index b = c.offsets[i], e = c.offsets[i + 1];
            const Real* vi = &c.v[3 * i];
            expectNear(loops[v].rate(rec0.data(), b, e, c.v.data(), vi),
                       loops[0].rate(rec0.data(), b, e, c.v.data(), vi), "rate");
            Real k0[3], k1[3];
            loops[0].kr(rec0.data(), b, e, c.kr.data(), c.kr[i], k0);
            loops[v].kr(rec0.data(), b, e, c.kr.data(), c.kr[i], k1);
            for (int d = 0; d < 3; ++d) expectNear(k1[d], k0[d], "kr");
            const ForceSums f0 = loops[0].forces(i, rec0.data(), w0.data(), b, e, c.x.data(),
                                                 c.v.data(), c.rho.data(), c.kr.data(), 0.3, 4.0);
            const ForceSums f1 = loops[v].forces(i, rec0.data(), w0.data(), b, e, c.x.data(),
                                                 c.v.data(), c.rho.data(), c.kr.data(), 0.3, 4.0);
            for (int d = 0; d < 3; ++d)
                expectNear(f1.a[d], f0.a[d], "viscosity"), expectNear(f1.dv[d], f0.dv[d], "xsph"),
                    expectNear(f1.kg[d], f0.kg[d], "warm start");
        }
    }
    EXPECT_GT(lengths_off_eight, 0);
}

TEST(FluidPairLoops, PortableDensityIsTheKernelSum) {
    // The portable loop against CubicSplineKernel in double: densities to float
    // precision, the pair gradient antisymmetric and equal to m_j grad W_ij.
    Cloud c = makeCloud();
    const CubicSplineKernel W(2.0);
    const SplineConstants k = splineConstants(W);
    std::vector<DfsphPair> rec(c.idx.size());
    std::vector<float> w(c.idx.size());
    const DfsphPairLoops p = dfsphPairLoops().front();
    for (Index i = 0; i < c.n; ++i) {
        const DensitySums s =
            p.density(i, c.n, c.idx.data(), c.offsets[i], c.offsets[i + 1], c.x.data(),
                      c.mass.data(), c.warm.data(), k, rec.data(), w.data());
        Real rho = 0;
        for (Index e = c.offsets[i]; e < c.offsets[i + 1]; ++e) {
            const Index j = c.idx[e];
            if (j >= c.n) {
                EXPECT_EQ(rec[e].j, i);
                EXPECT_EQ(rec[e].x, 0.0f);
                continue;
            }
            const Vec3 r(c.x[3 * i] - c.x[3 * j], c.x[3 * i + 1] - c.x[3 * j + 1],
                         c.x[3 * i + 2] - c.x[3 * j + 2]);
            rho += c.mass[j] * W.W(r.norm());
            const Vec3 g = c.mass[j] * W.grad(r, r.norm());
            EXPECT_NEAR(rec[e].x, g.x(), 1e-5 * (1 + g.norm()));
            EXPECT_NEAR(rec[e].y, g.y(), 1e-5 * (1 + g.norm()));
            EXPECT_NEAR(rec[e].z, g.z(), 1e-5 * (1 + g.norm()));
        }
        EXPECT_NEAR(s.rho, rho, 1e-5 * rho);
    }
}

TEST(FluidPairLoops, DfsphRunsAgreeAcrossVersions) {
    // A block thrown at a tank's wall, 25 DFSPH steps with each version (brute-force
    // neighbour lists): the same motion to round-off, as the vector loops only sum in
    // another order.
    const std::vector<DfsphPairLoops> loops = dfsphPairLoops();
    if (loops.size() == 1) GTEST_SKIP() << "this processor runs only the portable loops";
    FluidSettings s;
    s.solver = SolverKind::DFSPH;
    s.stiffness = 1000;
    s.radius = 0.04, s.viscosity = 0.05, s.xsph = 0.1, s.wall_friction = 20;
    const Real spacing = 0.02;
    Boundary tank;
    tank.kind = Boundary::Kind::Box;
    tank.name = "tank";
    tank.min = Vec3(0, 0, 0), tank.max = Vec3(0.3, 0.3, 0.3), tank.inside = true;
    const WallSet walls({tank});
    std::vector<Vec3Array> x;
    int iterations = 0;
    for (const DfsphPairLoops& l : loops) {
        DfsphSolver solver(s, l);
        solver.setup(walls, spacing);
        FluidParticles p;
        for (int k = 0; k < 8; ++k)
            for (int j = 0; j < 8; ++j)
                for (int i = 0; i < 8; ++i) {
                    p.x.push_back(Vec3(0.05 + i * spacing, 0.02 + j * spacing, 0.05 + k * spacing));
                    p.v.push_back(Vec3(-1.5, -0.5, 0));
                    p.mass.push_back(solver.particleMass(spacing));
                    p.density.push_back(s.rest_density), p.pressure.push_back(0);
                }
        BoundarySamples none;
        spatial::NeighbourLists nl;
        int it = 0;
        for (int step = 0; step < 25; ++step) {
            nl.offsets.assign(1, 0), nl.indices.clear();
            for (Index i = 0; i < p.size(); ++i) {
                for (Index j = 0; j < p.size(); ++j)
                    if ((p.x[i] - p.x[j]).squaredNorm() <= s.radius * s.radius)
                        nl.indices.push_back(j);
                nl.offsets.push_back(Index(nl.indices.size()));
            }
            solver.resize(p.size());
            const StepResult r = solver.step(StepContext{p, nl, none, 0.002, Vec3(0, -9.81, 0)});
            it += r.iterations;
        }
        x.push_back(p.x);
        iterations = it;
    }
    EXPECT_GT(iterations, 25 * 3);  // both solves iterated: the comparison means something
    for (std::size_t v = 1; v < x.size(); ++v)
        for (std::size_t i = 0; i < x[0].size(); ++i) {
            ASSERT_LT((x[v][i] - x[0][i]).norm(), 1e-9) << loops[v].name << " particle " << i;
            ASSERT_TRUE(x[0][i].allFinite());
        }
}

TEST(FluidPairLoops, EverySphVersionMatchesThePortableOne) {
    const std::vector<SphPairLoops> loops = sphPairLoops();
    ASSERT_STREQ(loops.front().name, "portable");
    if (loops.size() == 1) GTEST_SKIP() << "this processor runs only the portable loops";
    Cloud c = makeCloud();
    std::vector<Real> pr2, mr;
    for (Index i = 0; i < c.n; ++i)
        pr2.push_back(0.3 + 0.1 * c.warm[i]), mr.push_back(c.mass[i] / c.rho[i]);
    const Real h = 2;
    const Poly6Kernel p6(h);
    const SpikyKernel sp(h);
    const ViscosityKernel vi(h);
    const SphConstants k{h, h * h, p6.k, sp.kg, vi.kl};
    for (std::size_t v = 1; v < loops.size(); ++v) {
        SCOPED_TRACE(loops[v].name);
        for (Index i = 0; i < c.n; ++i) {
            const Index b = c.offsets[i], e = c.offsets[i + 1];
            bool s0 = false, s1 = true;
            const Real r0 =
                loops[0].density(i, c.n, c.idx.data(), b, e, c.x.data(), c.mass.data(), k, &s0);
            const Real r1 =
                loops[v].density(i, c.n, c.idx.data(), b, e, c.x.data(), c.mass.data(), k, &s1);
            EXPECT_EQ(s0, i % 5 == 0);
            EXPECT_EQ(s1, s0);
            EXPECT_GT(r0, c.mass[i] * p6.W(0));
            expectNear(r1, r0, "density");
            Real a0[3], a1[3], w0[3], w1[3], d0[3], d1[3], m0[3], m1[3];
            loops[0].forces(i, c.n, c.idx.data(), b, e, c.x.data(), c.v.data(), c.mass.data(),
                            mr.data(), pr2.data(), c.rho.data(), k, a0, w0, m0);
            loops[v].forces(i, c.n, c.idx.data(), b, e, c.x.data(), c.v.data(), c.mass.data(),
                            mr.data(), pr2.data(), c.rho.data(), k, a1, w1, m1);
            loops[0].xsph(i, c.n, c.idx.data(), b, e, c.x.data(), c.v.data(), c.mass.data(),
                          c.rho.data(), k, d0);
            loops[v].xsph(i, c.n, c.idx.data(), b, e, c.x.data(), c.v.data(), c.mass.data(),
                          c.rho.data(), k, d1);
            // Without XSPH the same pressure and viscosity sums.
            Real a2[3], w2[3];
            loops[v].forces(i, c.n, c.idx.data(), b, e, c.x.data(), c.v.data(), c.mass.data(),
                            mr.data(), pr2.data(), c.rho.data(), k, a2, w2, nullptr);
            for (int d = 0; d < 3; ++d) {
                EXPECT_EQ(a2[d], a1[d]);
                EXPECT_EQ(w2[d], w1[d]);
                expectNear(m0[d], d0[d], "merged xsph");
                expectNear(m1[d], d0[d], "merged xsph");
            }
            for (int d = 0; d < 3; ++d) {
                ASSERT_TRUE(std::isfinite(a0[d]) && std::isfinite(a1[d]))
                    << "particle " << i;  // coincident pair
                expectNear(a1[d], a0[d], "pressure"), expectNear(w1[d], w0[d], "viscosity");
                expectNear(d1[d], d0[d], "xsph");
            }
        }
    }
}

TEST(FluidPairLoops, PortableSphLoopsAreTheKernelSums) {
    // The portable WCSPH loops against the kernels' own formulas for one particle.
    Cloud c = makeCloud();
    std::vector<Real> pr2(c.n, 0.25), mr;
    for (Index i = 0; i < c.n; ++i) mr.push_back(c.mass[i] / c.rho[i]);
    const Real h = 2;
    const Poly6Kernel p6(h);
    const SpikyKernel sp(h);
    const ViscosityKernel vk(h);
    const SphConstants k{h, h * h, p6.k, sp.kg, vk.kl};
    const SphPairLoops p = sphPairLoops().front();
    const Index i = 171;  // interior
    Real rho = 0;
    Vec3 ap = Vec3::Zero(), av = Vec3::Zero(), dv = Vec3::Zero();
    const Vec3 xi(&c.x[3 * i]), vi(&c.v[3 * i]);
    for (Index e = c.offsets[i]; e < c.offsets[i + 1]; ++e) {
        const Index j = c.idx[e];
        if (j >= c.n) continue;
        const Vec3 r = xi - Vec3(&c.x[3 * j]), vj(&c.v[3 * j]);
        rho += c.mass[j] * p6.W(r.squaredNorm());
        if (j == i) continue;
        ap -= c.mass[j] * (pr2[i] + pr2[j]) * sp.grad(r, r.norm());
        av += c.mass[j] / c.rho[j] * vk.laplacian(r.norm()) * (vj - vi);
        dv += 2 * c.mass[j] / (c.rho[i] + c.rho[j]) * p6.W(r.squaredNorm()) * (vj - vi);
    }
    bool samples = false;
    EXPECT_NEAR(p.density(i, c.n, c.idx.data(), c.offsets[i], c.offsets[i + 1], c.x.data(),
                          c.mass.data(), k, &samples),
                rho, 1e-12 * rho);
    Real a[3], w[3], d[3], m[3];
    p.forces(i, c.n, c.idx.data(), c.offsets[i], c.offsets[i + 1], c.x.data(), c.v.data(),
             c.mass.data(), mr.data(), pr2.data(), c.rho.data(), k, a, w, m);
    p.xsph(i, c.n, c.idx.data(), c.offsets[i], c.offsets[i + 1], c.x.data(), c.v.data(),
           c.mass.data(), c.rho.data(), k, d);
    for (int q = 0; q < 3; ++q) {
        EXPECT_NEAR(a[q], ap[q], 1e-12 * (1 + ap.norm()));
        EXPECT_NEAR(w[q], av[q], 1e-12 * (1 + av.norm()));
        EXPECT_NEAR(d[q], dv[q], 1e-12 * (1 + dv.norm()));
        EXPECT_NEAR(m[q], dv[q], 1e-12 * (1 + dv.norm()));
    }
    EXPECT_GT(ap.norm() + av.norm(), 0);
}

}  // namespace
}  // namespace tomato::fluid
