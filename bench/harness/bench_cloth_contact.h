#pragma once
// The "cloth" part of `tomato bench contact --json`: the cloth-obstacle contact stage's
// cost (scene/cloth_contact_stage.h) in the tablecloth scene (scenes/tablecloth_on_table.tomato:
// a tablecloth on a table mesh) at 64^2 and 128^2 vertices, the cloth starting flat on the
// table top (at its thickness above it), so that the part over the top rests on it and
// the rest falls past the edges during the timed steps.
// The cloth steps with symplectic Euler, unfiltered, at 70 % of its predicted largest
// stable dt. After `warmup` coupling steps, `steps` are timed; one frame is one coupling
// step (fps = 1 / dt, the cloth's own dt, so one symplectic sub-step per coupling step). The
// baseline is the same World's "cloth" stage: the unconstrained symplectic step of the same cloth,
// measured over the same steps.
//
// JSON (names are a contract), one object per size:
//   {"scene", "grid", "cloth_vertices", "dt", "steps",
//    "us_per_step": {"cloth", "cloth_contact"},
//    "contacts_per_step", "us_per_contact" (cloth_contact stage / contacts),
//    "contact_over_cloth" (cloth_contact / cloth)}
#include <nlohmann/json.hpp>
#include <vector>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchClothContactOptions {
    bool quick = false;           // a 16^2 cloth, 2 timed steps: for tests
    std::vector<int> sizes;       // grid N (N x N vertices); empty: 64 and 128
    int warmup = 40, steps = 40;  // coupling steps
    ProgressHook progress;
};

nlohmann::json benchClothContact(const BenchClothContactOptions& options);

}  // namespace tomato::bench
