#pragma once
// `tomato bench surface --json`: the fluid surface (thesis ch. 7, src/surface) of a
// settled dam break: the column of `tomato bench sph` (a wide, 2a high, a deep; spacing
// 0.0125 m, SPH radius r = 0.025 m) at rest over the tank's floor, 4a x a/2 x a, on a
// jittered cubic lattice (synthesised, not simulated: settling 1e6 particles takes
// hours here). Per particle count, voxel (r/2, r/4), method and thread count:
//   naive            one neighbour query per sample, every sample of the bounding box;
//   hash             one neighbour list per hash cell, sparse grid (sec. 7.2);
//   hash_visibility  the same with the visibility correction and volume restoration
//                    against a membrane through the liquid (a 64 x 64 cloth grid across
//                    the tank at a quarter of the liquid's depth);
//   openvdb          OpenVDB's ParticlesToLevelSet (spheres of the Zhu-Bridson radius,
//                    at least 1.5 voxels, below which it makes no surface) and
//                    VolumeToMesh at the same voxel (only when built with OpenVDB).
// JSON (names are a contract):
//   {"runs": [{"particles", "voxel", "method", "threads", "seconds", "triangles",
//              "samples_evaluated", "peak_bytes"}], "openvdb": true|false}
// seconds: the best of `repeats` runs (after one untimed warm-up); peak_bytes: the
// method's own buffers (grid, lists, mesh; OpenVDB: its grid and mesh) at the end.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchSurfaceOptions {
    bool quick = false;                // 5e3 particles, one repeat: for tests
    bool large = false;                // add the 1e6 runs (minutes)
    std::vector<int> sizes;            // particle counts; empty: 1e5 (and 1e6 with large)
    std::vector<int> threads;          // empty: 1 and 2
    std::vector<std::string> methods;  // empty: all
    int repeats = 3;
    ProgressHook progress;
};

nlohmann::json benchSurface(const BenchSurfaceOptions& options);

}  // namespace tomato::bench
