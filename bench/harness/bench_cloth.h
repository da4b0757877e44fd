#pragma once
// `tomato bench cloth --json`: the cloth solver's benchmarks (thesis ch. 4).
// Reproductions of fig. 4.12 (step time against vertex count at k0 = 1e6, every
// integrator), fig. 4.9 (largest stable dt against the filter's lambda: Algorithm 2's
// prediction and the bisection), fig. 4.13 (time to simulate one second against k0,
// 1e3 .. 1e8: where implicit wins), the filter's gain and cost, and the stiff 128^2
// backward-Euler step (k = 1000/L0) with each linear solver. Flags: bench/README.md;
// results: docs/benchmarks.md "## Cloth". Sheet: 1 m x 1 m, N x N vertices, structural + shear +
// bend springs, two corners pinned, default material unless a row says otherwise.
//
// JSON (names are a contract):
//   {"threads": int,
//    "step_time": [{"case", "integrator", "solver", "n", "vertices", "dt", "ms_per_step",
//                   "cpu_ms_per_step", "iterations", "factorizations", "stable"}],
//    "filter": {"lambda", "n", "dt_max_unfiltered", "dt_max_filtered", "gain",
//               "predicted_filtered", "cost_fraction", "step_cost_fraction", "filter_ms",
//               "step_ms"},
//    "symplectic": {"n", "springs", "plain_baseline_cpu_ms", "cloth_step_cpu_ms",
//                   "cloth_step_over_plain", "filtered_step_cpu_ms"},
//    "dt_max_vs_lambda": [{"lambda", "predicted", "empirical"}],
//    "time_vs_k0": [{"k0", "integrator", "dt", "seconds_per_simulated_second", "stable"}]}
// step_time "case": "k0=1e6" (fig. 4.12), "stiff" (k = 1000/L0, our 0.2 kg sheet) or
// "stiff_unit_mass" (the same with 1 kg per vertex: the conditioning of the peer figure).
// "iterations" is the mean linear-solver iteration count per step (0 for explicit),
// "factorizations" the CHOLMOD numeric factorisations over the timed steps.
// cost_fraction = the filter's own time / the unfiltered symplectic Euler step, 128^2;
// step_cost_fraction = (filtered Cloth::step - plain Cloth::step) / plain, same run.
// "symplectic": Cloth::step at 128^2 against a plain textbook loop (the peer's driver),
// CPU ms, best of five interleaved rounds. Stiff rows' "solver": cg_jacobi, cg_multigrid,
// cholmod_metis, cholmod_metis_reused_pcg.
#include <nlohmann/json.hpp>
#include <vector>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchClothOptions {
    bool quick = false;      // tiny sizes and few steps: for tests (about a second)
    std::vector<int> sizes;  // fig. 4.12 N values; empty: 16, 32, 64, 128, 256 (quick: 8, 16)
    bool stiff = true;       // the stiff 128^2 backward-Euler rows (quick: 16^2)
    int threads = 0;         // OpenMP threads; 0: leave as is
    ProgressHook progress;   // called before each size, table or k0; empty: none
};

nlohmann::json benchCloth(const BenchClothOptions& options);

}  // namespace tomato::bench
