#pragma once
// `tomato bench sph --json`: the SPH solvers of thesis 9.1 on a dam break (a column a
// wide, 2a high and a deep against the left wall of a 4a x 2.5a x a tank), per solver,
// particle count and thread count. Results: docs/benchmarks.md "## SPH".
//
// JSON (names are a contract):
//   {"runs": [{"solver", "particles", "threads", "steps", "dt", "us_per_particle_step",
//              "sim_seconds_per_wall_second", "wall_seconds", "mean_density_error",
//              "max_density_error", "mean_iterations", "neighbour_search"}]}
// Timing covers `steps` fixed steps after two warm-up steps, neighbour search included.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tomato::app {

struct BenchSphOptions {
    bool quick = false;                // ~1500 particles, 2 steps: for tests
    std::vector<long> sizes;           // empty: 1e4 and 1e5
    std::vector<std::string> solvers;  // empty: sph, dfsph, clavet
    std::vector<int> threads;          // empty: 1 and 2
    int steps = 0;                     // 0: 10 (quick: 2)
};

nlohmann::json benchSph(const BenchSphOptions& options);

}  // namespace tomato::app
