#pragma once
// `tomato bench sph --json`: the SPH solvers of thesis 9.1 on a dam break (a column a
// wide, 2a high and a deep against the left wall of a 4a x 2.5a x a tank), per solver,
// particle count and thread count. Flags: bench/README.md; results: docs/benchmarks.md
// "## SPH".
//
// JSON (names are a contract):
//   {"runs": [{"solver", "particles", "threads", "steps", "dt", "dt_min", "dt_max",
//              "start", "sim_seconds", "us_per_particle_step",
//              "sim_seconds_per_wall_second", "wall_seconds", "cpu_seconds",
//              "cpu_us_per_particle_step", "mean_density_error",
//              "max_density_error", "mean_iterations", "capped_solves", "sound_speed",
//              "sph_cfl", "density_tolerance", "max_density_tolerance",
//              "divergence_tolerance", "cfl", "fixed_dt", "neighbour_search", "pair_loops"}]}
// A setting that does not apply to the run is reported as 0: sound_speed for dfsph;
// sph_cfl for clavet and dfsph; the tolerances and cfl for sph and clavet; cfl and
// sph_cfl under a fixed dt.
// The timed interval is `duration` simulated seconds from the start of the collapse
// (after two untimed warm-up steps; "start" is where timing began), `large_duration`
// for runs over 50,000 particles (so the default 1e5 runs finish in minutes), neighbour
// search included; "dt" is the mean step, "sim_seconds" the interval actually timed.
// cpu_* is the process CPU time (all threads): on a loaded machine the 1-thread
// cpu figure is the one comparable across runs.
// sph runs at a fixed dt = sph_cfl h / (c + vmax), clavet at 0.4 h / (c + vmax),
// c = sound_speed_factor x vmax (vmax = sqrt(4 g a), the front speed). 0.4 is the
// classical acoustic factor (Monaghan 1992); on this dam break WCSPH keeps the same mean
// density error up to 1.0 and explodes at 1.5, so its cheapest setting for an error, the
// fair one to compare with, is a large step: default 0.8 (docs/benchmarks.md "## SPH");
// dfsph runs CFL-adaptive (factor cfl, at most h / vmax) since it has no sound speed to
// resolve, with density_tolerance as its
// mean-compression target (with a step count, `steps`, it runs at the fixed step
// cfl h / vmax instead, so exactly that many steps are timed); fixed_dt > 0
// overrides both. "capped_solves" counts the DFSPH pressure solves that stopped at
// the iteration cap instead of the tolerance.
// XSPH 0.1 for sph and 0.05 for dfsph (as the sample scenes), none for clavet.
// max_density_tolerance > 0: DFSPH's density solve also runs until its worst
// predicted compression is at most this (FluidSettings::max_density_tolerance).
// match_tolerances non-empty: instead of "runs" (left empty), the matched ladder (DFSPH
// against WCSPH at equal measured density error) per size, 1 thread: {"matched":
// [{"particles_requested", "levels": [{
//   "density_tolerance", "dfsph_mean_density_error", "sph_mean_density_error",
//   "sound_speed_factor", "matched", "search_runs", "dfsph_wall_per_sim_second",
//   "dfsph_cpu_per_sim_second", "sph_wall_per_sim_second", "sph_cpu_per_sim_second",
//   "wall_ratio", "cpu_ratio", "cfl", "dfsph": run, "sph": run}]}]}: per tolerance, one
// DFSPH run and a secant search on WCSPH's sound speed (at most match_max_runs
// runs, WCSPH runs reused across levels) until WCSPH's mean density error is within
// match_within (relative) of DFSPH's; ratios are WCSPH / DFSPH seconds per
// simulated second. match_cfls, if given, holds one DFSPH CFL factor per tolerance
// (each level's "cfl"), so one ladder compares DFSPH at its cheapest setting for each
// error level (a larger step with a tighter tolerance can beat a smaller step with a
// looser one at the same measured error); empty: `cfl` for every level.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchSphOptions {
    bool quick = false;                // ~1500 particles, 2 steps: for tests
    std::vector<long> sizes;           // empty: 1e4 and 1e5
    std::vector<std::string> solvers;  // empty: sph, dfsph, clavet
    std::vector<int> threads;          // empty: 1 and 2
    int steps = 0;                     // > 0: time this many steps instead of `duration` (quick: 2)
    double duration = 0.5;             // simulated seconds timed
    double large_duration = 0.1;       // the same, for runs of more than 50,000 particles
    double sound_speed_factor = 10;    // sph / clavet: c = factor x vmax (~1 % compression)
    double cfl = 0.15;                 // dfsph (fraction of h per step at the fastest particle)
    double sph_cfl = 0.8;              // sph: dt = sph_cfl h / (c + vmax)
    double density_tolerance = 0.0005;  // dfsph: mean compression (fraction of rho0)
    double fixed_dt = 0;                // > 0: every solver at this fixed dt (SPlisHSPlasH's 1 ms)
    double max_density_tolerance = 0;   // dfsph: worst-particle compression bound, 0 = none
    double divergence_tolerance = 0.001;   // dfsph: divergence solve's per-step density change
    std::vector<double> match_tolerances;  // non-empty: the matched DFSPH / WCSPH ladder
    std::vector<double> match_cfls;        // ladder: DFSPH's cfl per tolerance (empty: cfl)
    double match_within = 0.1;             // ladder: relative mismatch of the mean errors accepted
    int match_max_runs = 5;                // ladder: WCSPH search runs per level at most
    std::string pair_loops;                // sph / dfsph pair loops by name ("" = fastest)
    ProgressHook progress;  // called before each run (ladder: each level); empty: none
};

nlohmann::json benchSph(const BenchSphOptions& options);

}  // namespace tomato::bench
