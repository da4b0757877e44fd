// Cloth solver benchmarks (thesis figs. 4.9, 4.12): symplectic Euler step at
// 128^2, velocity-filter overhead, stiff backward Euler with CG and CHOLMOD, step time
// against vertex count at k0 = 1e6 per integrator, dt_max against lambda.
// 1 m x 1 m sheet, N x N vertices, structural + shear + bend springs, two corners pinned.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "cloth/cloth.h"
#include "cloth/explicit_integrators.h"
#include "cloth/implicit_integrators.h"
#include "cloth/multigrid.h"
#include "cloth/springs.h"
#include "cloth/stability.h"
#include "cloth/velocity_filter.h"
#include "harness/plain_cloth_baseline.h"

using namespace tomato;
using namespace tomato::cloth;
using tomato::bench::PlainClothBaseline;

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

// Same-run baseline for the peer figure (docs/benchmarks.md "## Cloth"): the plain
// textbook symplectic Euler of harness/plain_cloth_baseline.h (the one `tomato bench cloth`
// times too), one thread. What Cloth::step adds on top (the instability check, pins, the
// external buffer) is the difference.
void BM_PlainSymplecticEulerBaseline(benchmark::State& state) {
    const int n = int(state.range(0));
    const auto c = gridCorners(n, n);
    PlainClothBaseline plain(makeGrid(n, n, 1, 1, Vec3(0, 1, 0)), Material{}, {c[0], c[1]}, 1e-5,
                             kGravity);
    for (int k = 0; k < 10; ++k) plain.step();
    for (auto _ : state) {
        plain.step();
        benchmark::DoNotOptimize(plain.positions().data());
    }
}
BENCHMARK(BM_PlainSymplecticEulerBaseline)->Arg(128)->Unit(benchmark::kMillisecond);

void BM_SymplecticEulerStep(benchmark::State& state) { explicitStep(state, 0); }
void BM_SymplecticEulerFilteredStep(benchmark::State& state) { explicitStep(state, 1.0); }
BENCHMARK(BM_SymplecticEulerStep)->Args({128, 1})->Args({128, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SymplecticEulerFilteredStep)
    ->Args({128, 1})
    ->Args({128, 2})
    ->Unit(benchmark::kMillisecond);

// Stiff 128^2 backward Euler: k = 1000 / L0 (L0 = 1/127 m), dt = 0.01, CG tol 1e-6.
void BM_BackwardEulerStiff(benchmark::State& state) {
    const int n = int(state.range(0));
    // 0 CG, 1 CHOLMOD METIS, 2 CHOLMOD AMD, 3 CHOLMOD METIS factor reused as PCG preconditioner,
    // 4 CG + aggregation multigrid V-cycle (tol 1e-6, cap 1000)
    const int solver = int(state.range(1));
    omp_set_num_threads(int(state.range(2)));
    const bool unit_mass = state.range(3) != 0;  // 1 kg per vertex: the peer's conditioning
    Material mat;
    const Real k = 1000 * (n - 1);
    mat.stretch = mat.shear = mat.bend = k;
    const auto c = gridCorners(n, n);
    const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3(0, 1, 0));
    std::vector<char> pins(n * n, 0);
    pins[c[0]] = pins[c[1]] = 1;
    auto masses = lumpedMasses(mesh, mat.mass);
    if (unit_mass) masses.assign(masses.size(), 1.0);
    ForceModel f(buildSprings(mesh, mat), masses, pins, mat);
    CholmodOptions reuse;
    reuse.refactor_iterations = 8;
    reuse.tolerance = 1e-6;
    f.setGravity(kGravity);
    std::unique_ptr<LinearSolver> linear = solver == 4   ? makeMultigridCgSolver(f, 1e-6, 1000)
                                           : solver == 0 ? makeCgSolver(1e-6, 1000)
                                           : solver == 1 ? makeCholmodSolver(CholmodOrdering::Metis)
                                           : solver == 2 ? makeCholmodSolver(CholmodOrdering::Amd)
                                                         : makeCholmodSolver(reuse);
    LinearSolver* lin = linear.get();
    auto integ = makeImplicitIntegrator(IntegratorKind::BackwardEuler, f, std::move(linear));
    ClothState st;
    st.x = mesh.rest;
    st.v.assign(n * n, Vec3::Zero());
    integ->step(st, f, 0.01);  // warm-up (CHOLMOD: symbolic analysis)
    Real iterations = 0;
    const int factors0 = lin->factorizations();
    for (auto _ : state) {
        integ->step(st, f, 0.01);
        iterations += integ->lastIterations();
    }
    state.counters["cg_iterations"] = iterations / Real(state.iterations());
    state.counters["factorizations"] = lin->factorizations() - factors0;
    state.counters["max_speed"] = [&] {
        Real vmax = 0;
        for (const Vec3& q : st.v) vmax = std::max(vmax, q.norm());
        return vmax;
    }();
    state.SetLabel(std::string(solver == 4   ? "cg+multigrid"
                               : solver == 0 ? "cg+jacobi"
                               : solver == 1 ? "cholmod metis"
                               : solver == 2 ? "cholmod amd"
                                             : "cholmod metis reused as pcg preconditioner") +
                   (unit_mass ? ", 1 kg per vertex" : ", 0.2 kg sheet"));
}
// Iterations(20) for the reused factor: the factorisation is amortised over the steps.
BENCHMARK(BM_BackwardEulerStiff)
    ->Args({128, 0, 1, 0})
    ->Args({128, 4, 1, 0})
    ->Args({128, 1, 1, 0})
    ->Args({128, 2, 1, 0})
    ->Args({128, 0, 1, 1})
    ->Args({128, 4, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_BackwardEulerStiff)
    ->Args({128, 3, 1, 0})
    ->Args({128, 3, 1, 1})
    ->Args({128, 3, 2, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);

// Parts of one multigrid-PCG iteration on the stiff 0.2 kg sheet's matrix (flat sheet,
// dt 0.01): 0 numeric setup (update), 1 V-cycle (apply), 2 product A x (block form),
// 3 Eigen's product A x (what Jacobi-CG does per iteration), for the per-iteration budget.
void BM_MultigridParts(benchmark::State& state) {
    const int n = 128, part = int(state.range(0));
    omp_set_num_threads(1);
    Material mat;
    mat.stretch = mat.shear = mat.bend = 1000 * (n - 1);
    const auto c = gridCorners(n, n);
    const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3(0, 1, 0));
    std::vector<char> pins(n * n, 0);
    pins[c[0]] = pins[c[1]] = 1;
    ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), pins, mat);
    JacobianAssembly J(f);
    Vec3Array v(n * n, Vec3::Zero());
    J.fill(mesh.rest, v, 1, -0.01, -1e-4, JacobianMode::Definite, true);
    AggregationMultigrid mg(f);
    mg.update(J.matrix());
    VectorX r = VectorX::Random(3 * n * n), z(3 * n * n);
    for (auto _ : state) {
        if (part == 0)
            mg.update(J.matrix());
        else if (part == 1)
            mg.apply(r, z);
        else if (part == 2)
            mg.multiply(r, z);
        else
            z.noalias() = J.matrix() * r;
        benchmark::DoNotOptimize(z.data());
    }
    state.SetLabel(part == 0   ? "update"
                   : part == 1 ? "v-cycle"
                   : part == 2 ? "block A x"
                               : "eigen A x");
}
BENCHMARK(BM_MultigridParts)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// Why the filter is not fused into the force pass (docs/cloth.md): empirical dt_max by
// bisection on the 24^2 sheet (default damped material, or undamped with arg 1) of plain
// symplectic Euler, Algorithm 1 (filter the kicked velocity) and the fused variant (the
// exchange on the step's input velocity, as the force loop would see it:
// v' = F v + h a(x, v)). Same perturbed start and 10x energy criterion for the three.
void BM_FilterFusionDtMax(benchmark::State& state) {
    omp_set_num_threads(1);
    const int n = 24;
    const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
    Material mat;
    if (state.range(0) != 0) mat.damping_model = DampingModel::None;
    const auto c = gridCorners(n, n);
    std::vector<char> pins(n * n, 0);
    pins[c[0]] = pins[c[1]] = 1;
    ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), pins, mat);
    VelocityFilter filter(f, 1.0), structural(f, 1.0, FilterNeighbours::Structural);
    const auto stable = [&](int mode, Real h) {
        std::mt19937 rng(1);
        std::uniform_real_distribution<Real> u(-1, 1);
        Vec3Array x = mesh.rest, v(n * n, Vec3::Zero()), a, w;
        for (int i = 0; i < n * n; ++i)
            if (!pins[i]) x[i] += 1e-3 / (n - 1) * Vec3(u(rng), u(rng), u(rng));
        const Real e0 = f.kineticEnergy(v) + f.springEnergy(x);
        for (int k = 0; k < 400; ++k) {
            if (mode == 2) {
                w = v;
                filter.apply(w);
                f.computeAccelerations(x, v, a);
                for (int i = 0; i < n * n; ++i) v[i] = w[i] + h * a[i];
            } else {
                f.computeAccelerations(x, v, a);
                for (int i = 0; i < n * n; ++i) v[i] += h * a[i];
                if (mode == 1) filter.apply(v);
                if (mode == 3) structural.apply(v);
            }
            for (int i = 0; i < n * n; ++i) x[i] += h * v[i];
            const Real e = f.kineticEnergy(v) + f.springEnergy(x);
            if (!std::isfinite(e) || e > 10 * e0) return false;
        }
        return true;
    };
    Real dt[4] = {0, 0, 0, 0};
    for (auto _ : state)
        for (int mode = 0; mode < 4; ++mode) {
            Real lo = 1e-5, hi = 1e-2;
            for (int it = 0; it < 30; ++it) {
                const Real mid = std::sqrt(lo * hi);
                (stable(mode, mid) ? lo : hi) = mid;
            }
            dt[mode] = lo;
        }
    state.counters["plain_ms"] = 1e3 * dt[0];
    state.counters["algorithm1_ms"] = 1e3 * dt[1];
    state.counters["fused_ms"] = 1e3 * dt[2];
    state.counters["structural_ms"] = 1e3 * dt[3];  // Algorithm 1 over the stretch springs only
    state.SetLabel(state.range(0) ? "undamped" : "damped");
}
BENCHMARK(BM_FilterFusionDtMax)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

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
    const Real dt = isImplicit(kind) ? 0.01 : std::min(0.01, 0.9 * undampedBound(kind, 1e6));
    cloth.step(dt, kGravity);
    for (auto _ : state) benchmark::DoNotOptimize(cloth.step(dt, kGravity));
    state.counters["dt"] = dt;
    state.counters["vertices"] = n * n;
    state.SetLabel(std::string(toString(kind)));
}
BENCHMARK(BM_StepAtK0)
    ->ArgsProduct({{16, 32, 64, 128, 256},
                   {int(IntegratorKind::SymplecticEuler), int(IntegratorKind::Verlet),
                    int(IntegratorKind::RK4), int(IntegratorKind::BackwardEuler)}})
    ->Unit(benchmark::kMillisecond);

// Filter cost on the path Cloth::step takes (the double-buffered stepInto, check sums
// included), bare integrator, 128^2, one thread: arg 0 no filter, 1 Algorithm 1 (lambda = 1,
// all springs), 2 lambda = 1 over the structural springs only. Cost = (filtered - plain) /
// plain from the same run.
void BM_FilterCost(benchmark::State& state) {
    omp_set_num_threads(1);
    const int n = 128, mode = int(state.range(0));
    const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3(0, 1, 0));
    const Material mat;
    const auto c = gridCorners(n, n);
    std::vector<char> pins(n * n, 0);
    pins[c[0]] = pins[c[1]] = 1;
    ForceModel f(buildSprings(mesh, mat), lumpedMasses(mesh, mat.mass), pins, mat);
    f.setGravity(kGravity);
    auto integ = makeExplicitIntegrator(
        IntegratorKind::SymplecticEuler, f, mode == 0 ? 0.0 : 1.0,
        mode == 2 ? FilterNeighbours::Structural : FilterNeighbours::AllSprings);
    ClothState a, b;
    a.x = mesh.rest, a.v.assign(n * n, Vec3::Zero());
    b = a;
    StepSums sums;
    for (int k = 0; k < 10; ++k) integ->stepInto(a, b, f, 1e-5, sums), std::swap(a, b);
    for (auto _ : state) {
        integ->stepInto(a, b, f, 1e-5, sums);
        std::swap(a, b);
        benchmark::DoNotOptimize(sums);
    }
    state.SetLabel(mode == 0 ? "no filter" : mode == 1 ? "all springs" : "structural");
}
BENCHMARK(BM_FilterCost)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// A floor for the filter's cost (the target: "at most 5 % of a symplectic Euler step"). The
// cheapest conceivable form of Algorithm 1's exchange on a regular N x N grid: structure
// of arrays, padded rows (no border tests), each vertex gathering its 12 spring
// neighbours (structural, shear, bend) as acc_i = sum_d c_d w_(i+o_d) - (sum_d c_d) w_i,
// one FMA per neighbour and component, fully vectorised, no kick, no position update, no
// AoS <-> SoA conversion. Arg 0: 0 = one weight per direction (exact only inside a
// uniform sheet), 1 = a weight per vertex and direction (what borders, pins and masses
// need); arg 1: instruction set 0 = the build's (x86-64 baseline, SSE2), 1 = AVX2 + FMA,
// 2 = AVX-512. Whatever Cloth::step does, its filter cannot cost less than this.
struct FilterFloorGrid {
    static constexpr int N = 128, P = N + 4;  // 2 halo cells on every side (bend springs)
    std::vector<double> w[3], out[3], coef, csum;
    FilterFloorGrid() : coef(12 * std::size_t(N) * N, 0.1), csum(std::size_t(N) * N, 1.2) {
        for (int a = 0; a < 3; ++a) {
            w[a].assign(std::size_t(P) * P, 0.0);
            out[a].assign(std::size_t(N) * N, 0.0);
            for (int k = 0; k < P * P; ++k) w[a][k] = 1e-3 * (k % 97) - 0.01 * a;
        }
    }
};

template <bool kPerVertex>
[[gnu::always_inline]] inline void filterFloorSweep(FilterFloorGrid& g) {
    constexpr int N = FilterFloorGrid::N, P = FilterFloorGrid::P;
    constexpr int off[12] = {1, -1, P, -P, P + 1, P - 1, -P + 1, -P - 1, 2, -2, 2 * P, -2 * P};
    for (int r = 0; r < N; ++r) {
        const std::size_t base = std::size_t(r + 2) * P + 2, row = std::size_t(r) * N;
        const double* __restrict X = g.w[0].data() + base;
        const double* __restrict Y = g.w[1].data() + base;
        const double* __restrict Z = g.w[2].data() + base;
        double* __restrict ox = g.out[0].data() + row;
        double* __restrict oy = g.out[1].data() + row;
        double* __restrict oz = g.out[2].data() + row;
        const double* __restrict C = g.coef.data() + 12 * row;
        const double* __restrict S = g.csum.data() + row;
#pragma GCC ivdep
        for (int i = 0; i < N; ++i) {
            const double q = kPerVertex ? S[i] : 1.2;
            double sx = -q * X[i], sy = -q * Y[i], sz = -q * Z[i];
            for (int k = 0; k < 12; ++k) {
                const double ck = kPerVertex ? C[k * N + i] : 0.1;
                sx += ck * X[i + off[k]], sy += ck * Y[i + off[k]], sz += ck * Z[i + off[k]];
            }
            ox[i] = X[i] + sx, oy[i] = Y[i] + sy, oz[i] = Z[i] + sz;
        }
    }
}
template <bool kPerVertex>
void filterFloorBase(FilterFloorGrid& g) {
    filterFloorSweep<kPerVertex>(g);
}
template <bool kPerVertex>
[[gnu::target("avx2,fma")]] void filterFloorAvx2(FilterFloorGrid& g) {
    filterFloorSweep<kPerVertex>(g);
}
template <bool kPerVertex>
[[gnu::target("avx512f,avx512vl,fma,prefer-vector-width=512")]] void filterFloorAvx512(
    FilterFloorGrid& g) {
    filterFloorSweep<kPerVertex>(g);
}

void BM_FilterFloor(benchmark::State& state) {
    const bool per_vertex = state.range(0) != 0;
    const int isa = int(state.range(1));
    if ((isa == 1 && !(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))) ||
        (isa == 2 && !__builtin_cpu_supports("avx512f"))) {
        state.SkipWithError("instruction set not supported by this CPU");
        return;
    }
    using Sweep = void (*)(FilterFloorGrid&);
    const Sweep table[2][3] = {
        {filterFloorBase<false>, filterFloorAvx2<false>, filterFloorAvx512<false>},
        {filterFloorBase<true>, filterFloorAvx2<true>, filterFloorAvx512<true>}};
    const Sweep sweep = table[per_vertex][isa];
    FilterFloorGrid g;
    for (auto _ : state) {
        sweep(g);
        benchmark::DoNotOptimize(g.out[0].data());
        benchmark::ClobberMemory();
    }
    state.SetLabel(std::string(per_vertex ? "weight per vertex" : "weight per direction") +
                   (isa == 0   ? ", baseline ISA"
                    : isa == 1 ? ", AVX2"
                               : ", AVX-512"));
}
BENCHMARK(BM_FilterFloor)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMicrosecond);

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
BENCHMARK(BM_DtMaxVsLambda)
    ->Arg(0)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
