#pragma once
// `tomato sweep SCENE --set PATH=V1,V2 ... --out DIR [--runner local|parallel|slurm]` and
// `tomato sweep collect DIR` (docs/cluster.md). The sweep folder is self-contained:
//   DIR/sweep.json            the manifest: each variant's parameters, how tasks run
//   DIR/variants/NNNN.tomato  the variants, written by the scene writer
//   DIR/assets/               copies of the meshes, maps and textures they use
//   DIR/runs/NNNN/            each task's `tomato run` output (report.json, log.txt)
//   DIR/sweep.jobs            the task command lines (parallel runner)
//   DIR/sweep.sbatch          the Slurm job array (slurm runner)
//   DIR/results.csv, DIR/results.json   written by `tomato sweep collect`
// Every task runs confined to DIR (`tomato run --confine DIR`) and resumable
// (`--resume DIR/runs/NNNN --checkpoint-every N`), so a requeued task continues.
#include <iosfwd>
#include <string>
#include <vector>

namespace tomato::app {

struct SweepOptions {
    std::string scene;
    std::vector<std::string> sets;  // "PATH=V1,V2,..."
    std::string out_dir;
    std::string runner = "local";   // local | parallel | slurm
    int jobs = 1;                   // local and parallel: tasks side by side
    bool dry_run = false;           // parallel, slurm: write the job file, run nothing
    int checkpoint_every = 10;      // frames between each task's checkpoints (0: none)
    int threads = 1;                // OpenMP threads of each task (slurm: --cpus-per-task)
    std::string time = "01:00:00";  // slurm: --time of each task
    std::string mem = "2G";         // slurm: --mem of each task
    std::string partition;          // slurm: --partition (empty: the cluster's default)
    std::string tomato;             // the tomato binary tasks run (default: this one)
    std::string sbatch = "sbatch";  // the submit command (tests point it at their cluster)
    bool quiet = false;
};

int sweepCommand(const SweepOptions& options, std::ostream& out, std::ostream& err);

struct CollectOptions {
    std::string dir;
    std::vector<std::string> plot;  // {X, Y}: also DIR/plot_Y_vs_X.png
};

int collectCommand(const CollectOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tomato::app
