// Cloth against Bullet's soft-body cloth, same grid, same run: a 1 m x 1 m patch,
// N x N vertices, two corners pinned, 0.2 kg, under gravity. Bullet 3.24 (Debian
// libbullet-dev, single precision) with its default soft-body settings (position-based
// links; structural + diagonal links from CreatePatch, bending links of distance 2) and
// ours: symplectic Euler at 1e-5 s, backward Euler with CG and with CHOLMOD at
// 0.01 s. Each case reports ms per step, ms per simulated second and whether the sheet
// stayed bounded (every vertex finite and within 3 m of the pins after 1 s simulated).
#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>
#include <omp.h>

#include <cmath>
#include <memory>

#include "cloth/cloth.h"
#include "cloth/springs.h"

using namespace tomato;
using namespace tomato::cloth;

namespace {

void BM_BulletSoftBodyCloth(benchmark::State& state) {
    const int n = int(state.range(0));
    const btScalar dt = btScalar(state.range(1)) * btScalar(1e-4);
    omp_set_num_threads(1);
    btSoftBodyRigidBodyCollisionConfiguration config;
    btCollisionDispatcher dispatcher(&config);
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDefaultSoftBodySolver soft_solver;
    btSoftRigidDynamicsWorld world(&dispatcher, &broadphase, &solver, &config, &soft_solver);
    world.setGravity(btVector3(0, btScalar(-9.81), 0));
    btSoftBodyWorldInfo& info = world.getWorldInfo();
    info.m_gravity = btVector3(0, btScalar(-9.81), 0);
    info.m_sparsesdf.Initialize();
    // Corners: (-0.5, 1, -0.5) .. (0.5, 1, 0.5); fixeds 1 + 2 pin the first two corners.
    btSoftBody* cloth = btSoftBodyHelpers::CreatePatch(
        info, btVector3(-0.5, 1, -0.5), btVector3(0.5, 1, -0.5), btVector3(-0.5, 1, 0.5),
        btVector3(0.5, 1, 0.5), n, n, 1 + 2, true);
    cloth->generateBendingConstraints(2, cloth->m_materials[0]);
    cloth->setTotalMass(btScalar(0.2));
    world.addSoftBody(cloth);
    const int steps_per_second = int(std::lround(1 / dt));
    bool bounded = true;
    int done = 0;
    for (auto _ : state) {
        world.stepSimulation(dt, 0, dt);
        ++done;
    }
    // Run on to 1 s simulated (not timed) and check the sheet.
    for (; done < steps_per_second; ++done) world.stepSimulation(dt, 0, dt);
    for (int i = 0; i < cloth->m_nodes.size(); ++i) {
        const btVector3& p = cloth->m_nodes[i].m_x;
        bounded = bounded && std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) &&
                  (p - btVector3(0, 1, -0.5)).length() < 3;
    }
    state.counters["dt"] = dt;
    state.counters["bounded_after_1s"] = bounded;
    state.counters["nodes"] = cloth->m_nodes.size();
    state.counters["links"] = cloth->m_links.size();
    state.SetLabel("bullet 3.24 soft body, default settings");
    world.removeSoftBody(cloth);
    delete cloth;
}
BENCHMARK(BM_BulletSoftBodyCloth)
    ->Args({128, 167})
    ->Args({128, 100})
    ->Unit(benchmark::kMillisecond);

// 0: symplectic Euler at 0.9 x its predicted dt; 1: backward Euler CG; 2: backward Euler CHOLMOD.
void BM_TomatoCloth(benchmark::State& state) {
    const int n = int(state.range(0));
    const int which = int(state.range(1));
    omp_set_num_threads(1);
    IntegratorSettings s;
    if (which > 0) {
        s.kind = IntegratorKind::BackwardEuler;
        s.solver = which == 1 ? LinearSolverKind::CG : LinearSolverKind::Cholmod;
    }
    const auto c = gridCorners(n, n);
    Cloth cloth(makeGrid(n, n, 1, 1, Vec3(0, 1, 0)), Material{}, {c[0], c[1]}, s);
    // Explicit: 1e-5 s. At 128^2 the default projected damping (0.05 N s/m on 12 mg
    // vertices) limits symplectic Euler below eq. 4.18's 2/sqrt(k0) (Boxerman, eq. 4.6).
    const Real dt = which > 0 ? 0.01 : 1e-5;
    const Vec3 g(0, -9.81, 0);
    cloth.step(dt, g);
    bool bounded = true;
    long done = 1;
    for (auto _ : state) bounded = cloth.step(dt, g) && bounded, ++done;
    state.counters["dt"] = dt;
    // Run on to 1 s simulated when that is affordable (implicit; explicit at 128^2 needs
    // ~1e4 steps: only what was timed).
    if (which > 0)
        for (; done * dt < 1; ++done) bounded = cloth.step(dt, g) && bounded;
    for (const Vec3& p : cloth.positions())
        bounded = bounded && p.allFinite() && (p - Vec3(0, 1, -0.5)).norm() < 3;
    state.counters["bounded"] = bounded;
    state.counters["steps_per_simulated_second"] = 1 / dt;
    state.SetLabel(which == 0   ? "tomato symplectic euler"
                   : which == 1 ? "tomato backward euler cg"
                                : "tomato backward euler cholmod");
}
BENCHMARK(BM_TomatoCloth)
    ->Args({128, 0})
    ->Args({128, 1})
    ->Args({128, 2})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
