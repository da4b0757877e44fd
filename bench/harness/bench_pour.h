#pragma once
// The "pour" part of `tomato bench contact --json`: the contact stage's cost in the pour
// scene (scenes/pour_on_handkerchief.tomato: a handkerchief pinned at its four corners)
// with the water already arriving, at 1e4 and 1e5 particles: a block of that many falls
// onto the cloth at 1 m/s from half a spacing above it. After `warmup` coupling steps,
// `steps` are timed; one frame is one coupling step (fps = 1 / dt, fixed dt).
// Target (issue 18): contact + broad phase at most 30 % of the fluid stage at 1e5.
//
// JSON (names are a contract), one object per size:
//   {"particles", "cloth_vertices", "dt", "steps",
//    "us_per_step": {"cloth", "neighbours", "fluid", "broad_phase", "contact"},
//    "contacts_per_step", "us_per_contact" (contact stage / contacts),
//    "contact_over_fluid" ((broad_phase + contact) / fluid),
//    "leaks_dt", "leaks_4dt" (leaks over warm-up and timed steps at dt, and the same run
//    at 4 dt; null when that run went unstable, with "unstable_4dt" its message)}
#include <nlohmann/json.hpp>
#include <vector>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchPourOptions {
    bool quick = false;         // 2e3 particles, 2 steps: for tests
    std::vector<long> sizes;    // particles; empty: 1e4 and 1e5
    int warmup = 8, steps = 5;  // coupling steps
    ProgressHook progress;
};

nlohmann::json benchPour(const BenchPourOptions& options);

}  // namespace tomato::bench
