#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "app/bench_cloth.h"
#include "app/bench_hash.h"
#include "app/bench_sph.h"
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

    StudyCommandOptions study_opt;
    bool study_json = false;
    auto* study = app.add_subcommand("study", "Error against run time of every cloth integrator (JSON on stdout)");
    study->add_option("SCENE", study_opt.scene, "scene file")->required();
    study->add_flag("--json", study_json, "print the JSON report (the only format; accepted for scripts)");
    study->add_option("--plot", study_opt.plot, "also draw a log-log PNG of error against seconds");
    study->add_option("--cloth", study_opt.cloth, "which cloth (default: the first)");
    study->add_option("--duration", study_opt.study.duration, "simulated seconds (default: the scene's)");
    study->add_option("--lambda", study_opt.study.lambda, "filter strength of the filtered runs")->check(CLI::PositiveNumber);
    study_opt.study.jobs = defaultJobs();
    // --jobs below 1 is refused by the command itself, with a message that says why.
    study->add_option("--jobs", study_opt.study.jobs,
                      "runs side by side, one thread each (default: all cores); the numbers do not "
                      "depend on it, the timings share the cores");

    StabilityOptions stab_opt;
    bool stab_json = false;
    auto* stability = app.add_subcommand("stability", "Predicted vs empirical largest stable dt (JSON on stdout)");
    stability->add_option("SCENE", stab_opt.scene, "scene file")->required();
    stability->add_flag("--json", stab_json, "print the JSON report (the only format; accepted for scripts)");
    stability->add_option("--cloth", stab_opt.cloth, "which cloth (default: the first)");
    stability->add_option("--lambda", stab_opt.lambdas, "filter strengths to analyse (default: 0 1)");
    stability->add_option("--steps", stab_opt.steps, "steps per bisection trial")->check(CLI::PositiveNumber);
    stab_opt.jobs = defaultJobs();
    stability->add_option("--jobs", stab_opt.jobs,
                          "bisections side by side, one thread each (default: all cores); the "
                          "numbers do not depend on it");

    std::string bench_what;
    bool bench_json = false, bench_quick = false;
    std::vector<long> bench_sizes;
    auto* bench = app.add_subcommand("bench", "Thesis reproductions and scale benchmarks (JSON on stdout)");
    bench->add_option("WHAT", bench_what, "hash | sph | cloth")
        ->required()
        ->check(CLI::IsMember({"hash", "sph", "cloth"}));
    bench->add_flag("--json", bench_json, "print the JSON report (the only format; accepted for scripts)");
    bench->add_flag("--quick", bench_quick, "tiny sizes (a smoke test, seconds)");
    bench->add_option("--sizes", bench_sizes,
                      "particle counts (hash: 1e4 1e5 1e6; sph: 1e4 1e5) or grid sizes N (cloth: 16 .. 256)");
    std::vector<std::string> bench_solvers;
    std::vector<int> bench_threads;
    bench->add_option("--solvers", bench_solvers, "sph: solvers to time (default sph dfsph clavet)");
    bench->add_option("--threads", bench_threads, "sph: thread counts (default 1 2); hash, cloth: the thread count");
    std::vector<double> bench_match;
    std::vector<double> bench_match_cfl;
    double bench_duration = 0;
    bench->add_option("--match", bench_match,
                      "sph: DFSPH density tolerances of the matched ladder (WCSPH's sound speed searched to "
                      "DFSPH's measured density error at each), e.g. 0.001 0.0002");
    bench->add_option("--match-cfl", bench_match_cfl,
                      "sph: DFSPH's CFL factor for each --match tolerance (default 0.15 for all), e.g. 0.15 0.2");
    bench->add_option("--duration", bench_duration, "sph: simulated seconds timed per run (default 0.5)")
        ->check(CLI::PositiveNumber);
    double bench_sph_cfl = 0;
    bench->add_option("--sph-cfl", bench_sph_cfl,
                      "sph: WCSPH's step factor, dt = F h / (c + vmax) (default 0.8; 0.4 is the classical one)");
    std::string bench_pair_loops;
    bench->add_option("--pair-loops", bench_pair_loops,
                      "sph: the sph / dfsph pair loops, portable or avx512 (default: the fastest this processor runs)");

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
    if (*bench) try {
        if (bench_what == "cloth") {
            BenchClothOptions o;
            o.quick = bench_quick;
            for (long n : bench_sizes) o.sizes.push_back(int(n));
            if (!bench_threads.empty()) o.threads = bench_threads.front();
            std::cout << benchCloth(o).dump(2) << '\n';
            return kOk;
        }
        if (bench_what == "sph") {
            BenchSphOptions o;
            o.quick = bench_quick;
            o.sizes = bench_sizes;
            o.solvers = bench_solvers;
            o.threads = bench_threads;
            o.match_tolerances = bench_match;
            o.match_cfls = bench_match_cfl;
            o.pair_loops = bench_pair_loops;
            if (bench_sph_cfl != 0) o.sph_cfl = bench_sph_cfl;
            if (bench_duration > 0) o.duration = bench_duration;
            std::cout << benchSph(o).dump(2) << '\n';
            return kOk;
        }
        BenchHashOptions o;
        o.quick = bench_quick;
        o.scaleSizes = bench_sizes;
        if (!bench_threads.empty()) o.threads = bench_threads.front();
        std::cout << benchHash(o).dump(2) << '\n';
        return kOk;
    } catch (const InputError& e) {
        // A bad benchmark option (e.g. a negative tolerance): nothing printed on stdout.
        std::cerr << e.what() << '\n';  // what() starts with "error: "
        return kBadInput;
    }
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
