#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "app/bench_command.h"
#include "app/commands.h"
#include "app/parallel_jobs.h"
#include "app/stability_report.h"
#include "app/study.h"
#include "core/error.h"

namespace tomato::app {

int runCommandLine(int argc, char** argv) {
    CLI::App app{"tomato: liquids interacting with thin deformable shells"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "tomato 0.1.0");

    std::string check_scene;
    auto* check =
        app.add_subcommand("check", "Validate a scene; exit 0, or 2 with file:line:col errors");
    check->add_option("SCENE", check_scene, "scene file")->required();

    RunOptions run_opt;
    int frames = 0, threads = 0;
    auto* run =
        app.add_subcommand("run", "Simulate a scene headless, writing frames and report.json");
    run->add_option("SCENE", run_opt.scene, "scene file")->required();
    run->add_option("--out", run_opt.out_dir, "output folder (created if missing)")->required();
    auto* frames_opt = run->add_option("--frames", frames, "stop after N frames");
    auto* threads_opt =
        run->add_option("--threads", threads, "OpenMP threads (default: all cores)");
    run->add_flag("--rib", run_opt.rib,
                  "also write frame_<frame>.rib for a RenderMan renderer (as output { rib })");
    run->add_flag("--rib-caustics", run_opt.rib_caustics,
                  "write the RIB files with the thesis' two-pass caustics (a photon pass, then the "
                  "beauty pass)");
    run->add_flag("--quiet", run_opt.quiet, "print nothing but errors");
    run->add_flag("--png", run_opt.png,
                  "also write frame_<frame>.png (at the scene's png size, default 640x480)");
    run->add_option("--gl", run_opt.gl,
                    "off-screen OpenGL for PNG frames: auto (EGL, then OSMesa), egl, osmesa")
        ->check(CLI::IsMember({"auto", "egl", "osmesa"}));

    StudyCommandOptions study_opt;
    bool study_json = false;
    auto* study = app.add_subcommand(
        "study", "Error against run time of every cloth integrator (JSON on stdout)");
    study->add_option("SCENE", study_opt.scene, "scene file")->required();
    study->add_flag("--json", study_json,
                    "print the JSON report (the only format; accepted for scripts)");
    study->add_option("--plot", study_opt.plot, "also draw a log-log PNG of error against seconds");
    study->add_option("--cloth", study_opt.cloth, "which cloth (default: the first)");
    study->add_option("--duration", study_opt.study.duration,
                      "simulated seconds (default: the scene's)");
    study->add_option("--lambda", study_opt.study.lambda, "filter strength of the filtered runs")
        ->check(CLI::PositiveNumber);
    study_opt.study.jobs = defaultJobs();
    // --jobs below 1 is refused by the command itself, with a message that says why.
    study->add_option("--jobs", study_opt.study.jobs,
                      "runs side by side, one thread each (default: all cores); the numbers do not "
                      "depend on it, the timings share the cores");

    StabilityOptions stab_opt;
    bool stab_json = false;
    auto* stability = app.add_subcommand(
        "stability", "Predicted vs empirical largest stable dt (JSON on stdout)");
    stability->add_option("SCENE", stab_opt.scene, "scene file")->required();
    stability->add_flag("--json", stab_json,
                        "print the JSON report (the only format; accepted for scripts)");
    stability->add_option("--cloth", stab_opt.cloth, "which cloth (default: the first)");
    stability->add_option("--lambda", stab_opt.lambdas,
                          "filter strengths to analyse (default: 0 1)");
    stability->add_option("--steps", stab_opt.steps, "steps per bisection trial")
        ->check(CLI::PositiveNumber);
    stab_opt.jobs = defaultJobs();
    stability->add_option("--jobs", stab_opt.jobs,
                          "bisections side by side, one thread each (default: all cores); the "
                          "numbers do not depend on it");

    CcdOptions ccd_opt;
    auto* ccd = app.add_subcommand(
        "ccd", "Vertex-face continuous collision detection on queries, one per line");
    ccd->add_option("FILE", ccd_opt.file,
                    "queries: 24 numbers a line, the point and the triangle's three corners at "
                    "the step's start, then the same four at its end")
        ->required();
    ccd->add_flag("--json", ccd_opt.json, "print only a summary: queries, hits, seconds");
    ccd->add_option("--eps", ccd_opt.eps,
                    "enlargement of the triangle (eq. 6.11), relative to its size")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);

    BenchCommand bench_cmd;
    auto* bench = addBenchCommand(app, bench_cmd);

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
    if (*ccd) return ccdCommand(ccd_opt, std::cout, std::cerr);
    if (*bench) return runBench(bench_cmd, std::cout, std::cerr, isatty(STDERR_FILENO) != 0);
    if (*stability) {
        stab_opt.progress = isatty(STDERR_FILENO) != 0;
        return stabilityCommand(stab_opt, std::cout, std::cerr);
    }
    if (*study) {
        study_opt.progress = isatty(STDERR_FILENO) != 0;
        return studyScene(study_opt, std::cout, std::cerr);
    }
    return kBadInput;
}

}  // namespace tomato::app
