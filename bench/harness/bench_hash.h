#pragma once
// `tomato bench hash --json`: the reproduction of thesis fig. 5.6 (hierarchical hash
// against the uniform hash at cell sizes 2^-3 .. 2^3 on the scenes of figs. 5.5 and
// 5.1) and a neighbour-list scale benchmark against the references (uniform hash,
// sorted cell list, nanoflann kd-tree). Flags: bench/README.md; results:
// docs/benchmarks.md "## Spatial hash".
//
// JSON (names are a contract):
//   {"threads",
//    "scenes": [{"name", "triangles", "vertices", "particles", "steps", "static_mesh",
//                "uniform": [{"cell", "seconds", "sph_seconds"}],
//                "hierarchical": {"seconds", "sph_seconds", "classes"}}],
//    "scale": [{"n", "structure", "seconds", "first_seconds", "cpu_seconds", "bytes",
//               "neighbours_per_particle"}]}
// scenes: "seconds" is creation + requests (triangle insertion, particle and vertex path
// queries) summed over the steps, "sph_seconds" the neighbour lists over the same steps.
// "static_mesh": the mesh was given once as a static obstacle (addStaticTriangles) rather
// than re-inserted every step; the plates are static unless reinsert_plates (the thesis
// re-inserts them), the waving cloth never is.
// scale: "seconds" is one full neighbour-list build by a structure reused from a
// previous step (as in a simulation), "first_seconds" the first build of a fresh one
// (allocation included), "cpu_seconds" the thread CPU time of the reused build (robust
// on a shared machine), "bytes" the capacity of the structure's arrays plus the lists.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchHashOptions {
    bool quick = false;                   // tiny sizes: for tests (well under a second)
    bool scenes = true;                   // run the fig. 5.6 scenes (20 steps, best of 3;
                                          // quick: 2 steps, 1 run)
    std::vector<long> scale_sizes;        // empty: 1e4, 1e5, 1e6 (quick: 2000)
    std::vector<std::string> structures;  // scale structures (hierarchical, uniform, cell_list,
                                          // nanoflann); empty: all four
    int threads = 1;                      // OpenMP threads (the thesis comparison is one thread)
    bool reinsert_plates = false;         // plates re-inserted every step, as in the thesis
    ProgressHook progress;                // called before each case; empty: none
};

nlohmann::json benchHash(const BenchHashOptions& options);

}  // namespace tomato::bench
