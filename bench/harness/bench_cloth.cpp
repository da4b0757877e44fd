#include "harness/bench_cloth.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <functional>
#include <memory>
#include <string>

#include "cloth/cloth.h"
#include "cloth/implicit_integrators.h"
#include "cloth/linear_solver.h"
#include "cloth/springs.h"
#include "cloth/stability.h"
#include "cloth/velocity_filter.h"
#include "core/error.h"
#include "core/timer.h"
#include "harness/plain_cloth_baseline.h"

namespace tomato::bench {

using namespace tomato::cloth;
using nlohmann::json;

namespace {

const Vec3 kGravity(0, -9.81, 0);

double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::vector<Index> twoCorners(int n) {
    const auto c = gridCorners(n, n);
    return {c[0], c[1]};
}

ClothMesh sheet(int n) { return makeGrid(n, n, 1, 1, Vec3(0, 1, 0)); }

// The default material scaled so that k0 (unfiltered, rest shape) is `k0`.
Material materialAtK0(int n, Real k0) {
    Material mat;
    const Cloth probe(sheet(n), mat, twoCorners(n), IntegratorSettings{});
    const Real scale = k0 / probe.k0();
    mat.stretch *= scale, mat.shear *= scale, mat.bend *= scale, mat.damping *= scale;
    return mat;
}

struct Timing {
    Real ms = 0, cpu_ms = 0, iterations = 0;
    bool stable = true;
};

// Mean over `steps` steps after one warm-up step (CHOLMOD's symbolic analysis, buffers).
Timing timeSteps(Cloth& cloth, Real dt, int steps) {
    Timing t;
    t.stable = cloth.step(dt, kGravity);
    Stopwatch wall;
    const double cpu0 = processCpuSeconds();
    for (int k = 0; k < steps && t.stable; ++k) {
        t.stable = cloth.step(dt, kGravity);
        t.iterations += cloth.lastSolverIterations();
    }
    t.ms = 1e3 * wall.seconds() / steps;
    t.cpu_ms = 1e3 * (processCpuSeconds() - cpu0) / steps;
    t.iterations /= steps;
    return t;
}

std::string integratorName(const IntegratorSettings& s) {
    std::string name(toString(s.kind));
    if (s.filter > 0) name = "filtered_" + name;
    return name;
}

json stepRow(const std::string& label, const IntegratorSettings& s, int n, Real dt, const Timing& t,
             int factorizations = 0) {
    return {{"case", label},
            {"integrator", integratorName(s)},
            {"solver", isImplicit(s.kind) ? std::string(toString(s.solver)) : std::string("none")},
            {"n", n},
            {"vertices", n * n},
            {"dt", dt},
            {"ms_per_step", t.ms},
            {"cpu_ms_per_step", t.cpu_ms},
            {"iterations", t.iterations},
            {"factorizations", factorizations},
            {"stable", t.stable}};
}

// Same-run baseline for the symplectic Euler target: the plain textbook loop
// (harness/plain_cloth_baseline.h) on the same sheet. CPU ms per step.
Real plainSymplecticMs(int n, int reps) {
    PlainClothBaseline plain(sheet(n), Material{}, twoCorners(n), 1e-5, kGravity);
    for (int k = 0; k < 10; ++k) plain.step();
    const double cpu0 = processCpuSeconds();
    for (int k = 0; k < reps; ++k) plain.step();
    const Real ms = 1e3 * (processCpuSeconds() - cpu0) / reps;
    volatile double sink = plain.positions()[plain.positions().size() / 2].y();
    (void)sink;
    return ms;
}

// The explicit dt of figs. 4.12/4.13: 0.9 x the predicted limit, at most 0.01 s.
Real explicitDt(const Cloth& cloth) { return std::min<Real>(0.01, 0.9 * cloth.predictedMaxDt()); }

// Fig. 4.12: every integrator at k0 = 1e6.
void figure412(json& rows, const std::vector<int>& sizes, int steps,
               const std::function<void(const std::string&)>& next) {
    for (int n : sizes) {
        next("fig. 4.12 step time " + std::to_string(n) + "^2");
        const Material mat = materialAtK0(n, 1e6);
        std::vector<IntegratorSettings> all;
        for (IntegratorKind kind :
             {IntegratorKind::SymplecticEuler, IntegratorKind::Verlet, IntegratorKind::RK4}) {
            IntegratorSettings s;
            s.kind = kind;
            all.push_back(s);
        }
        IntegratorSettings ffb;
        ffb.filter = 1.0;
        all.push_back(ffb);
        for (LinearSolverKind solver :
             {LinearSolverKind::CG, LinearSolverKind::Multigrid, LinearSolverKind::Cholmod}) {
            IntegratorSettings s;
            s.kind = IntegratorKind::BackwardEuler;
            s.solver = solver;
            s.cg_max_iterations = 1000;
            all.push_back(s);
        }
        for (const IntegratorSettings& s : all) {
            Cloth cloth(sheet(n), mat, twoCorners(n), s);
            const Real dt = isImplicit(s.kind) ? 0.01 : explicitDt(cloth);
            const int k = isImplicit(s.kind) ? std::max(2, steps / 10) : steps;
            rows.push_back(stepRow("k0=1e6", s, n, dt, timeSteps(cloth, dt, k)));
        }
    }
}

// The stiff sheet: k = 1000/L0 on every spring, dt = 0.01, backward Euler, each solver.
// With unit_mass every vertex weighs 1 kg (the conditioning behind the peer's 93 CG
// iterations); otherwise the default 0.2 kg sheet (h^2 k / m about 1e5 times larger).
void stiffRows(json& rows, int n, bool unit_mass, int steps) {
    Material mat;
    mat.stretch = mat.shear = mat.bend = 1000.0 * (n - 1);
    const ClothMesh mesh = sheet(n);
    std::vector<char> pins(n * n, 0);
    for (Index p : twoCorners(n)) pins[p] = 1;
    auto masses = lumpedMasses(mesh, mat.mass);
    if (unit_mass) masses.assign(masses.size(), 1.0);
    ForceModel forces(buildSprings(mesh, mat), masses, pins, mat);
    forces.setGravity(kGravity);
    struct Choice {
        const char* name;
        std::unique_ptr<LinearSolver> solver;
    };
    CholmodOptions reuse;
    reuse.refactor_iterations = 8;
    reuse.tolerance = 1e-6;
    std::vector<Choice> choices;
    choices.push_back({"cg_jacobi", makeCgSolver(1e-6, 2000)});
    choices.push_back({"cg_multigrid", makeMultigridCgSolver(forces, 1e-6, 2000)});
    choices.push_back({"cholmod_metis", makeCholmodSolver(CholmodOrdering::Metis)});
    choices.push_back({"cholmod_metis_reused_pcg", makeCholmodSolver(reuse)});
    for (Choice& c : choices) {
        LinearSolver* solver = c.solver.get();
        auto integrator =
            makeImplicitIntegrator(IntegratorKind::BackwardEuler, forces, std::move(c.solver));
        ClothState st;
        st.x = mesh.rest;
        st.v.assign(mesh.rest.size(), Vec3::Zero());
        integrator->step(st, forces, 0.01);  // warm-up: symbolic analysis, first factor
        const int f0 = solver->factorizations();
        Timing t;
        Stopwatch wall;
        const double cpu0 = processCpuSeconds();
        for (int k = 0; k < steps; ++k) {
            integrator->step(st, forces, 0.01);
            t.iterations += integrator->lastIterations();
            t.stable = t.stable && integrator->lastSolveSucceeded();
        }
        t.ms = 1e3 * wall.seconds() / steps;
        t.cpu_ms = 1e3 * (processCpuSeconds() - cpu0) / steps;
        t.iterations /= steps;
        for (const Vec3& p : st.x) t.stable = t.stable && p.allFinite() && p.norm() < 10;
        IntegratorSettings s;
        s.kind = IntegratorKind::BackwardEuler;
        const std::string name = c.name;
        s.solver = name == "cg_multigrid"     ? LinearSolverKind::Multigrid
                   : name.rfind("cg", 0) == 0 ? LinearSolverKind::CG
                                              : LinearSolverKind::Cholmod;
        json row = stepRow(unit_mass ? "stiff_unit_mass" : "stiff", s, n, 0.01, t,
                           solver->factorizations() - f0);
        row["solver"] = c.name;
        rows.push_back(row);
    }
}

}  // namespace

json benchCloth(const BenchClothOptions& o) {
    if (o.threads > 0) omp_set_num_threads(o.threads);
    json out;
    out["threads"] = omp_get_max_threads();
    const bool quick = o.quick;
    std::vector<int> sizes = o.sizes;
    if (sizes.empty())
        sizes = quick ? std::vector<int>{8, 16} : std::vector<int>{16, 32, 64, 128, 256};
    for (int n : sizes)
        if (n < 2)
            throw InputError("bench cloth: grid sizes must be >= 2, got " + std::to_string(n));
    const int steps = quick ? 3 : 50;
    const std::vector<Real> k0s =
        quick ? std::vector<Real>{1e3, 1e6} : std::vector<Real>{1e3, 1e4, 1e5, 1e6, 1e7, 1e8};
    const int total = int(sizes.size()) + (o.stiff ? 2 : 0) + 2 + int(k0s.size());
    auto next = [&](const std::string& label) {
        if (o.progress) o.progress(label, total);
    };

    json rows = json::array();
    figure412(rows, sizes, steps, next);
    if (o.stiff) {
        const int n = quick ? 16 : 128;
        next("stiff " + std::to_string(n) + "^2 backward Euler");
        stiffRows(rows, n, false, quick ? 2 : 10);
        next("stiff " + std::to_string(n) + "^2 backward Euler, unit mass");
        stiffRows(rows, n, true, quick ? 2 : 10);
    }
    out["step_time"] = rows;

    // Filter gain on a handkerchief-like sheet (default material, two corners pinned, no
    // gravity in the bisection), and its cost next to a symplectic Euler step at 128^2.
    {
        next("filter gain and cost");
        const int n = quick ? 8 : 24;
        const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
        const Material mat;
        EmpiricalOptions eo;
        eo.steps = quick ? 100 : 400;
        IntegratorSettings plain, filtered;
        filtered.filter = 1.0;
        const Real unfiltered = empiricalMaxDt(mesh, mat, twoCorners(n), plain, eo);
        const Real with_filter = empiricalMaxDt(mesh, mat, twoCorners(n), filtered, eo);
        const Cloth probe(mesh, mat, twoCorners(n), filtered);
        const int nc = quick ? 32 : 128;
        Cloth cloth(sheet(nc), mat, twoCorners(nc), plain);
        const int reps = quick ? 5 : 200;
        // Interleaved rounds, best round of each: the same load for the three.
        Cloth filtered_cloth(sheet(nc), mat, twoCorners(nc), filtered);
        Real plain_ms = 1e300, step_ms = 1e300, filtered_ms = 1e300;
        for (int round = 0; round < 5; ++round) {
            plain_ms = std::min(plain_ms, plainSymplecticMs(nc, std::max(1, reps / 5)));
            step_ms = std::min(step_ms, timeSteps(cloth, 1e-5, std::max(1, reps / 5)).cpu_ms);
            filtered_ms = std::min(filtered_ms,
                                   timeSteps(filtered_cloth, 1e-5, std::max(1, reps / 5)).cpu_ms);
        }
        out["symplectic"] = {{"n", nc},
                             {"springs", cloth.springs().size()},
                             {"plain_baseline_cpu_ms", plain_ms},
                             {"cloth_step_cpu_ms", step_ms},
                             {"cloth_step_over_plain", step_ms / plain_ms},
                             {"filtered_step_cpu_ms", filtered_ms}};
        const Timing step = timeSteps(cloth, 1e-5, reps);
        VelocityFilter filter(cloth.forceModel(), 1.0);
        Vec3Array v = cloth.velocities();
        filter.apply(v);
        const double cpu0 = processCpuSeconds();
        for (int k = 0; k < reps; ++k) filter.apply(v);
        const Real filter_ms = 1e3 * (processCpuSeconds() - cpu0) / reps;
        out["filter"] = {{"lambda", 1.0},
                         {"n", n},
                         {"dt_max_unfiltered", unfiltered},
                         {"dt_max_filtered", with_filter},
                         {"gain", with_filter / unfiltered},
                         {"predicted_filtered", probe.predictedMaxDt()},
                         {"cost_fraction", filter_ms / step.cpu_ms},
                         {"step_cost_fraction", (filtered_ms - step_ms) / step_ms},
                         {"filter_ms", filter_ms},
                         {"step_ms", step.cpu_ms},
                         {"cost_n", nc}};
    }

    // Fig. 4.9: dt_max against lambda, symplectic Euler, undamped 16^2 sheet.
    {
        next("fig. 4.9 dt_max against lambda");
        const int n = quick ? 8 : 16;
        const ClothMesh mesh = makeGrid(n, n, 1, 1, Vec3::Zero());
        Material mat;
        mat.damping_model = DampingModel::None;
        EmpiricalOptions eo;
        eo.steps = quick ? 100 : 400;
        json list = json::array();
        for (Real lambda :
             quick ? std::vector<Real>{0, 1} : std::vector<Real>{0, 0.25, 0.5, 1, 2, 4, 8}) {
            IntegratorSettings s;
            s.filter = lambda;
            const Cloth cloth(mesh, mat, twoCorners(n), s);
            list.push_back({{"lambda", lambda},
                            {"predicted", cloth.predictedMaxDt()},
                            {"empirical", empiricalMaxDt(mesh, mat, twoCorners(n), s, eo)}});
        }
        out["dt_max_vs_lambda"] = list;
    }

    // Fig. 4.13: time to simulate one second against k0. Each method runs at its dt
    // (explicit: 0.9 x predicted limit, at most 0.01; implicit: 0.01) for a sample of
    // steps; seconds per simulated second = time per step / dt.
    {
        const int n = quick ? 8 : 32;
        json list = json::array();
        for (Real k0 : k0s) {
            next("fig. 4.13 k0 = " + countLabel(long(k0)));
            const Material mat = materialAtK0(n, k0);
            std::vector<IntegratorSettings> all(4);
            all[1].filter = 1.0;
            all[2].kind = all[3].kind = IntegratorKind::BackwardEuler;
            all[2].solver = LinearSolverKind::CG;
            all[2].cg_max_iterations = 2000;
            all[3].solver = LinearSolverKind::Cholmod;
            for (const IntegratorSettings& s : all) {
                Cloth cloth(sheet(n), mat, twoCorners(n), s);
                const Real dt = isImplicit(s.kind) ? 0.01 : explicitDt(cloth);
                const int k = std::max(2, std::min(quick ? 5 : 200, int(std::ceil(1.0 / dt))));
                const Timing t = timeSteps(cloth, dt, k);
                std::string name = integratorName(s);
                if (isImplicit(s.kind)) name.append("_").append(toString(s.solver));
                list.push_back({{"k0", k0},
                                {"integrator", name},
                                {"dt", dt},
                                {"seconds_per_simulated_second", 1e-3 * t.ms / dt},
                                {"cpu_seconds_per_simulated_second", 1e-3 * t.cpu_ms / dt},
                                {"stable", t.stable}});
            }
        }
        out["time_vs_k0"] = list;
    }
    return out;
}

}  // namespace tomato::bench
