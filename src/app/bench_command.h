#pragma once
// `tomato bench hash|sph|cloth|contact|render`: the wiring of the benchmark harness (bench/harness,
// the tomato_bench library) into the tool. The flags are documented in bench/README.md.
#include <iosfwd>
#include <string>

#include "harness/bench_cloth.h"
#include "harness/bench_cloth_contact.h"
#include "harness/bench_contact.h"
#include "harness/bench_fold.h"
#include "harness/bench_hash.h"
#include "harness/bench_pour.h"
#include "harness/bench_render.h"
#include "harness/bench_sph.h"
#include "harness/bench_surface.h"

namespace CLI {
class App;
}

namespace tomato::app {

struct BenchCommand {
    std::string what;  // "hash", "sph" or "cloth": the subcommand given
    bench::BenchHashOptions hash;
    bench::BenchSphOptions sph;
    bench::BenchClothOptions cloth;
    bench::BenchRenderOptions render;
    bench::BenchContactOptions contact;
    bench::BenchSurfaceOptions surface;
    bench::BenchPourOptions pour;  // the "pour" rows of `bench contact`
    bool pour_enabled = true;
    bench::BenchFoldOptions fold;  // the "fold" rows of `bench contact` (self-contact)
    bool fold_enabled = true;
    bench::BenchClothContactOptions cloth_contact;  // the "cloth" rows of `bench contact`
    bool cloth_contact_enabled = true;
};

// Adds the `bench` subcommand and its three subcommands to `app`; parsing fills `command`.
CLI::App* addBenchCommand(CLI::App& app, BenchCommand& command);

// Runs the parsed command: the JSON report on `out`; errors on `err`, and a progress line
// there too when `progress` (the caller passes isatty(fileno(stderr))). Exit status: 0, or
// 2 for a bad option (nothing on `out`).
int runBench(BenchCommand command, std::ostream& out, std::ostream& err, bool progress);

}  // namespace tomato::app
