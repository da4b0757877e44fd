#pragma once
// `tomato bench render --json`: the off-screen renderer (src/render, docs/rendering.md)
// per frame, drawing (with the read-back) and PNG encoding timed apart, at each size,
// for the handkerchief (32x32 cloth, after 10 simulated frames) and for a dam break of
// about 1e5 particles (the initial column in its tank) with a 128x128 cloth above it,
// under each number of llvmpipe threads (LP_NUM_THREADS, set before each context).
// Target (issue 17): a 1920x1080 frame of the dam break scene in under 0.3 s.
//
// JSON (names are a contract):
//   {"renderer": GL_RENDERER of the first context,
//    "runs": [{"scene", "width", "height", "llvmpipe_threads", "backend", "particles",
//              "cloth_vertices", "frames", "render_seconds", "png_seconds",
//              "frame_seconds", "frame_seconds_min", "png_bytes"}],
//    "target": {"scene", "width", "height", "seconds", "best_frame_seconds", "met"}}
// *_seconds are means over `frames` timed frames after one untimed warm-up frame;
// frame_seconds = render + png.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchRenderOptions {
    bool quick = false;        // 160x120, a 4e3-particle dam and a 16x16 cloth, 2 frames: for tests
    std::vector<int> threads;  // llvmpipe threads; empty: 1 and 2
    int frames = 5;            // timed frames per run
    std::string gl = "auto";   // auto | egl | osmesa
    ProgressHook progress;
};

nlohmann::json benchRender(const BenchRenderOptions& options);

}  // namespace tomato::bench
