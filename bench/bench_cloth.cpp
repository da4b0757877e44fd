// Cloth solver benchmarks (thesis figs. 4.9, 4.12; issue 3): symplectic Euler step at
// 128^2, velocity-filter overhead, stiff backward Euler with CG and CHOLMOD, step time
// against vertex count at k0 = 1e6 per integrator, dt_max against lambda.
// 1 m x 1 m sheet, N x N vertices, structural + shear + bend springs, two corners pinned.
#include <benchmark/benchmark.h>
#include <omp.h>

#include "cloth/cloth.h"
#include "cloth/implicit_integrators.h"
#include "cloth/springs.h"
#include "cloth/stability.h"

using namespace tomato;
using namespace tomato::cloth;

namespace {

const Vec3 kGravity(0, -9.81, 0);

Cloth makeSheet(int n, const Material& mat, const IntegratorSettings& s) {
    const auto c = gridCorners(n, n);
    return Cloth(makeGrid(n, n, 1, 1, Vec3(0, 1, 0)), mat, {c[0], c[1]}, s);
}

void explicitStep(benchmark::State& state, Real lambda) {
    omp_set_num_threads(int(state.range(1)));
    const int n = int(state.range(0));
    IntegratorSettings s;
    s.filter = lambda;
    Cloth cloth = makeSheet(n, Material{}, s);
    const Real dt = 1e-5;
    for (int k = 0; k < 10; ++k) cloth.step(dt, kGravity);  // warm-up
    for (auto _ : state) benchmark::DoNotOptimize(cloth.step(dt, kGravity));
    state.counters["springs"] = Real(cloth.springs().size());
}

void BM_SymplecticEulerStep(benchmark::State& state) { explicitStep(state, 0); }
void BM_SymplecticEulerFilteredStep(benchmark::State& state) { explicitStep(state, 1.0); }
BENCHMARK(BM_SymplecticEulerStep)->Args({128, 1})->Args({128, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SymplecticEulerFilteredStep)->Args({128, 1})->Args({128, 2})->Unit(benchmark::kMillisecond);

// Stiff 128^2 backward Euler: k = 1000 / L0 (L0 = 1/127 m), dt = 0.01, CG tol 1e-6.
void BM_BackwardEulerStiff(benchmark::State& state) {
    const int n = int(state.range(0));
    const int solver = int(state.range(1));  // 0 CG, 1 CHOLMOD METIS, 2 CHOLMOD AMD
    omp_set_num_threads(int(state.range(2)));
    Material mat;
    const Real k = 1000 * (n - 1);
    mat.stretch = mat.shear = mat.bend = k;
    const auto c = gridCorners(n, n);
    const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3(0, 1, 0));
    std::vector<char> pins(n * n, 0);
    pins[c[0]] = pins[c[1]] = 1;
    ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), pins, mat);
    f.setGravity(kGravity);
    auto integ = makeImplicitIntegrator(IntegratorKind::BackwardEuler, f,
                                        solver == 0   ? makeCgSolver(1e-6, 1000)
                                        : solver == 1 ? makeCholmodSolver(CholmodOrdering::Metis)
                                                      : makeCholmodSolver(CholmodOrdering::Amd));
    ClothState st;
    st.x = mesh.rest;
    st.v.assign(n * n, Vec3::Zero());
    integ->step(st, f, 0.01);  // warm-up (CHOLMOD: symbolic analysis)
    Real iterations = 0;
    for (auto _ : state) {
        integ->step(st, f, 0.01);
        iterations += integ->lastIterations();
    }
    state.counters["cg_iterations"] = iterations / Real(state.iterations());
    state.SetLabel(solver == 0 ? "cg+jacobi" : solver == 1 ? "cholmod metis" : "cholmod amd");
}
BENCHMARK(BM_BackwardEulerStiff)
    ->Args({128, 0, 1})->Args({128, 0, 2})->Args({128, 1, 2})->Args({128, 2, 2})
    ->Unit(benchmark::kMillisecond)->Iterations(5);

// Fig. 4.12: step time against vertex count at k0 = 1e6 (stiffness scaled to it).
void BM_StepAtK0(benchmark::State& state) {
    const int n = int(state.range(0));
    const auto kind = IntegratorKind(state.range(1));
    omp_set_num_threads(2);
    Material mat;
    IntegratorSettings probe_settings;
    Cloth probe = makeSheet(n, mat, probe_settings);
    const Real scale = 1e6 / probe.k0();
    mat.stretch *= scale, mat.shear *= scale, mat.bend *= scale, mat.damping *= scale;
    IntegratorSettings s;
    s.kind = kind;
    Cloth cloth = makeSheet(n, mat, s);
    const Real dt = isImplicit(kind) ? 0.01 : std::min(0.01, 0.9 * predictedMaxDt(kind, 1e6));
    cloth.step(dt, kGravity);
    for (auto _ : state) benchmark::DoNotOptimize(cloth.step(dt, kGravity));
    state.counters["dt"] = dt;
    state.counters["vertices"] = n * n;
    state.SetLabel(std::string(toString(kind)));
}
BENCHMARK(BM_StepAtK0)
    ->ArgsProduct({{16, 32, 64, 128, 256}, {int(IntegratorKind::SymplecticEuler), int(IntegratorKind::Verlet),
                                           int(IntegratorKind::RK4), int(IntegratorKind::BackwardEuler)}})
    ->Unit(benchmark::kMillisecond);

// Fig. 4.9: dt_max against lambda (symplectic Euler, 16^2 sheet, default material).
void BM_DtMaxVsLambda(benchmark::State& state) {
    const Real lambda = Real(state.range(0)) / 4;
    omp_set_num_threads(1);
    Material mat;
    mat.damping_model = DampingModel::None;
    IntegratorSettings s;
    s.filter = lambda;
    const int n = 16;
    const auto c = gridCorners(n, n);
    const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
    Real empirical = 0, predicted = 0;
    for (auto _ : state) {
        Cloth cloth(mesh, mat, {c[0], c[1]}, s);
        predicted = cloth.predictedMaxDt();
        empirical = empiricalMaxDt(mesh, mat, {c[0], c[1]}, s);
    }
    IntegratorSettings plain;
    Cloth base(mesh, mat, {c[0], c[1]}, plain);
    state.counters["lambda"] = lambda;
    state.counters["predicted_dt"] = predicted;
    state.counters["empirical_dt"] = empirical;
    state.counters["empirical_over_unfiltered_pred"] = empirical / base.predictedMaxDt();
}
BENCHMARK(BM_DtMaxVsLambda)->Arg(0)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
