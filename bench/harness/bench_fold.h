#pragma once
// The "fold" part of `tomato bench contact --json`: the self-contact stage's cost in the
// folding scene (scenes/folding_cloth.tomato: a sheet doubled over, its bottom layer held
// at both ends, the top layer falling onto it) at 64^2 and 128^2 vertices (the sheet
// written as a temporary OBJ at that resolution, as wide as long, both ends of the bottom
// layer held along their whole width). The run starts as the scene does; once
// the layers touch (the first frame with contacts), `frames` frames of 1/100 s are timed.
// The cloth's dt is 0.9 x its predicted stable limit, so each coupling step is one
// symplectic-Euler step, timed in the same run as the baseline; the thickness keeps the
// scene's ratio to the spacing (3 mm at 2 cm).
// Target (issue 19): self-contact at 128^2 at most 2x the unconstrained symplectic step.
//
// JSON (names are a contract), one object per size:
//   {"grid", "vertices", "dt", "steps" (timed coupling steps), "warmup_steps",
//    "us_per_step": {"cloth", "self_contact"},
//    "contacts_per_step", "us_per_contact" (self_contact stage / contacts),
//    "fail_safe_share" (timed steps that needed rigid impact zones / steps),
//    "self_contact_over_cloth", "intersections" (summed over the timed frames; target 0)}
#include <nlohmann/json.hpp>
#include <vector>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchFoldOptions {
    bool quick = false;      // a 16^2 grid, 2 frames: for tests
    std::vector<int> sizes;  // grid sides; empty: 64 and 128
    int frames = 5;          // timed frames of 0.01 s
    ProgressHook progress;
};

nlohmann::json benchFold(const BenchFoldOptions& options);

}  // namespace tomato::bench
