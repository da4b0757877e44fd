#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "app/commands.h"

namespace tomato::app {

int runCommandLine(int argc, char** argv) {
    CLI::App app{"tomato: liquids interacting with thin deformable shells"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "tomato 0.1.0");

    std::string check_scene;
    auto* check = app.add_subcommand("check", "Validate a scene; exit 0, or 2 with file:line:col errors");
    check->add_option("SCENE", check_scene, "scene file")->required();

    RunOptions run_opt;
    int frames = 0, threads = 0;
    auto* run = app.add_subcommand("run", "Simulate a scene headless, writing frames and report.json");
    run->add_option("SCENE", run_opt.scene, "scene file")->required();
    run->add_option("--out", run_opt.out_dir, "output folder (created if missing)")->required();
    auto* frames_opt = run->add_option("--frames", frames, "stop after N frames");
    auto* threads_opt = run->add_option("--threads", threads, "OpenMP threads (default: all cores)");
    run->add_flag("--quiet", run_opt.quiet, "print nothing but errors");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 uses status 0 for --help/--version and 106-ish codes for usage errors;
        // usage errors are bad input (2) by our contract.
        const int rc = app.exit(e);
        return rc == 0 ? kOk : kBadInput;
    }

    if (*check) return checkScene(check_scene, std::cout, std::cerr);
    if (*run) {
        if (*frames_opt) run_opt.frames = frames;
        if (*threads_opt) run_opt.threads = threads;
        run_opt.progress = isatty(STDERR_FILENO) != 0;
        return runScene(run_opt, std::cout, std::cerr);
    }
    return kBadInput;
}

}  // namespace tomato::app
