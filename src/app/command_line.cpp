#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "app/bench_command.h"
#include "app/commands.h"
#include "app/parallel_jobs.h"
#include "app/stability_report.h"
#include "app/study.h"
#include "app/study_runner.h"
#include "app/sweep_command.h"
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
    run->add_option("SCENE", run_opt.scene,
                    "scene file (with --resume: optional, the checkpoint names it)");
    run->add_option("--out", run_opt.out_dir,
                    "output folder (created if missing); with --resume: that folder");
    run->add_option("--checkpoint-every", run_opt.checkpoint_every,
                    "write checkpoint.bin (the complete state) every N frames, atomically")
        ->check(CLI::PositiveNumber);
    run->add_option("--resume", run_opt.resume,
                    "continue the run in DIR from its checkpoint.bin (frames identical to an "
                    "uninterrupted run); without one yet, start at frame 1");
    run->add_option("--confine", run_opt.confine,
                    "refuse a scene, include, mesh, map, texture or --out outside DIR (after "
                    "resolving .. and symbolic links)");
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
    study->add_option("SCENE", study_opt.scene, "scene file");
    study->add_flag("--json", study_json,
                    "print the JSON report (the only format; accepted for scripts)");
    study->add_option("--plot", study_opt.plot, "also draw a log-log PNG of error against seconds");
    study->add_option("--cloth", study_opt.cloth, "which cloth (default: the first)");
    study->add_option("--duration", study_opt.study.duration,
                      "simulated seconds (default: the scene's)");
    std::vector<int> study_ladder;
    auto* study_ladder_opt =
        study
            ->add_option("--ladder", study_ladder,
                         "LOW HIGH: the dts of the ladder, anchor * 2^k for k in LOW..HIGH (the "
                         "anchor: symplectic Euler's predicted limit; default -4 2)")
            ->expected(2);
    study->add_option("--lambda", study_opt.study.lambda, "filter strength of the filtered runs")
        ->check(CLI::PositiveNumber);
    study_opt.study.jobs = defaultJobs();
    // --jobs below 1 is refused by the command itself, with a message that says why.
    study->add_option("--jobs", study_opt.study.jobs,
                      "runs side by side, one thread each (default: all cores); the numbers do not "
                      "depend on it, the timings share the cores");
    // --runner: the study's runs as the tasks of a sweep folder (app/study_runner.h).
    SweepOptions study_runner;
    auto* study_runner_opt =
        study
            ->add_option("--runner", study_runner.runner,
                         "run the study's runs as tasks: local (this process), parallel (GNU "
                         "parallel) or slurm (a job array and a collect job); needs --out")
            ->check(CLI::IsMember({"local", "parallel", "slurm"}));
    study->add_option("--out", study_runner.out_dir,
                      "--runner: the study folder (variants, runs, results.json)");
    study->add_flag("--dry-run", study_runner.dry_run,
                    "--runner: write the folder and job files, run or submit nothing");
    study->add_option("--threads", study_runner.threads,
                      "--runner: OpenMP threads per run (slurm: --cpus-per-task; default 1)");
    study->add_option("--time", study_runner.time, "slurm: time limit per task (default 01:00:00)");
    study->add_option("--mem", study_runner.mem, "slurm: memory per task (default 2G)");
    study->add_option("--partition", study_runner.partition,
                      "slurm: the partition (default: the cluster's)");
    study->add_option("--tomato", study_runner.tomato,
                      "--runner: the tomato binary the tasks run (default: this one)");
    study->add_option("--sbatch", study_runner.sbatch,
                      "slurm: the submit command (default sbatch)");
    StudyCollectOptions study_collect_opt;
    auto* study_collect = study->add_subcommand(
        "collect",
        "Analyse a study folder's runs (running further reference candidates it needs); JSON on "
        "stdout and in DIR/results.json");
    study_collect->add_option("DIR", study_collect_opt.dir, "the study folder")->required();
    study_collect->add_option("--plot", study_collect_opt.plot,
                              "also draw a log-log PNG of error against seconds");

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

    SweepOptions sweep_opt;
    sweep_opt.jobs = defaultJobs();
    auto* sweep = app.add_subcommand(
        "sweep",
        "Expand a parameter sweep into scene variants and run them (local, GNU parallel, Slurm)");
    sweep->add_option("SCENE", sweep_opt.scene, "the base scene file");
    sweep
        ->add_option("--set", sweep_opt.sets,
                     "PATH=V1,V2,...: a scene value and its values (repeat for a product), e.g. "
                     "cloth.hanky.stretch=1000,2000")
        ->allow_extra_args(false);
    sweep->add_option("--out", sweep_opt.out_dir, "the sweep folder (must not hold a sweep yet)");
    sweep
        ->add_option("--runner", sweep_opt.runner,
                     "local (this process), parallel (GNU parallel) or slurm")
        ->check(CLI::IsMember({"local", "parallel", "slurm"}));
    sweep->add_option("--jobs", sweep_opt.jobs,
                      "local, parallel: runs side by side (default: all cores)");
    sweep->add_flag(
        "--dry-run", sweep_opt.dry_run,
        "parallel, slurm: write sweep.jobs / sweep.sbatch without running or submitting");
    sweep->add_option("--checkpoint-every", sweep_opt.checkpoint_every,
                      "frames between each run's checkpoints (default 10; 0: none)");
    sweep->add_option("--threads", sweep_opt.threads,
                      "OpenMP threads per run (slurm: --cpus-per-task; default 1)");
    sweep->add_option("--time", sweep_opt.time, "slurm: time limit per task (default 01:00:00)");
    sweep->add_option("--mem", sweep_opt.mem, "slurm: memory per task (default 2G)");
    sweep->add_option("--partition", sweep_opt.partition,
                      "slurm: the partition (default: the cluster's)");
    sweep->add_option(
        "--tomato", sweep_opt.tomato,
        "the tomato binary the tasks run (default: this one; give the path on the nodes)");
    sweep->add_option("--sbatch", sweep_opt.sbatch, "slurm: the submit command (default sbatch)");
    sweep->add_flag("--quiet", sweep_opt.quiet, "print nothing but errors");
    CollectOptions collect_opt;
    auto* collect = sweep->add_subcommand(
        "collect", "Merge a sweep's reports into DIR/results.csv and DIR/results.json");
    collect->add_option("DIR", collect_opt.dir, "the sweep folder")->required();
    collect
        ->add_option("--plot", collect_opt.plot,
                     "X Y: also draw Y against X as DIR/plot_Y_vs_X.png")
        ->expected(2);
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
    if (*collect) return collectCommand(collect_opt, std::cout, std::cerr);
    if (*sweep) {
        if (sweep_opt.scene.empty()) {
            std::cerr << "error: tomato sweep SCENE --set PATH=V1,V2 --out DIR (or: tomato sweep "
                         "collect DIR)\n";
            return kBadInput;
        }
        return sweepCommand(sweep_opt, std::cout, std::cerr);
    }
    if (*ccd) return ccdCommand(ccd_opt, std::cout, std::cerr);
    if (*bench) return runBench(bench_cmd, std::cout, std::cerr, isatty(STDERR_FILENO) != 0);
    if (*stability) {
        stab_opt.progress = isatty(STDERR_FILENO) != 0;
        return stabilityCommand(stab_opt, std::cout, std::cerr);
    }
    if (*study_collect) return studyCollect(study_collect_opt, std::cout, std::cerr);
    if (*study) {
        if (*study_ladder_opt) {
            if (study_ladder[0] > study_ladder[1]) {
                std::cerr << "error: --ladder LOW HIGH needs LOW <= HIGH, got " << study_ladder[0]
                          << " " << study_ladder[1] << '\n';
                return kBadInput;
            }
            study_opt.study.ladder_low = study_ladder[0];
            study_opt.study.ladder_high = study_ladder[1];
        }
        if (study_opt.scene.empty()) {
            std::cerr << "error: tomato study SCENE [--runner R --out DIR] (or: tomato study "
                         "collect DIR)\n";
            return kBadInput;
        }
        if (*study_runner_opt) {
            study_runner.jobs = study_opt.study.jobs;
            return studyWithRunner(study_opt, study_runner, std::cout, std::cerr);
        }
        if (!study_runner.out_dir.empty() || study_runner.dry_run) {
            std::cerr << "error: --out and --dry-run are for a study with --runner "
                         "local|parallel|slurm\n";
            return kBadInput;
        }
        study_opt.progress = isatty(STDERR_FILENO) != 0;
        return studyScene(study_opt, std::cout, std::cerr);
    }
    return kBadInput;
}

}  // namespace tomato::app
