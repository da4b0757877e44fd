#pragma once
// `tomato study SCENE --runner local|parallel|slurm --out DIR` and `tomato study collect
// DIR` (docs/cluster.md "A study on a cluster"): the runs of a study (study.h) as the
// tasks of a sweep folder (app/sweep_folder.h), so that a study's ladder runs on GNU
// parallel or a Slurm job array, and the analysis read back from the runs' outputs.
//
// Each run of the ladder (every integrator, with and without the filter, at every dt)
// and the first candidate of the reference is a variant: the scene with the studied
// cloth alone, its integrator, dt and solver tolerance as the in-process study sets
// them, `on_instability stop`, and one frame as long as the study, so that the World
// takes exactly the study's steps (n = round(T / dt) steps of T / n) and the results
// agree with the in-process study to round-off. Its final state is read back, every
// double bit for bit, from the checkpoint.bin the task writes after its frame.
//
// The folder holds, beside the sweep folder's variants/, runs/ and assets/:
//   DIR/study.json           the manifest: the study's options, each variant's role
//                            (ladder or reference), integrator, lambda, dt, tolerance
//   DIR/study.jobs, DIR/study.sbatch, DIR/study-collect.sbatch   the runners' job files
//   DIR/results.json         the study's JSON (what `tomato study` prints), by collect
//
// The reference search is sequential (each further halving is run only when the one
// before is not accurate enough): `collect` runs those further candidates itself, one
// after another, each as one more task of the folder.
#include <iosfwd>
#include <string>

#include "app/study.h"
#include "app/sweep_command.h"

namespace tomato::app {

// Writes the folder and runs the tasks with runner.runner. Local and parallel: then
// collects, printing the study's JSON on `out`. Slurm: submits the job array and the
// collect step as a job that depends on it (afterany), or with runner.dry_run writes
// both scripts only. Messages go to `err`.
int studyWithRunner(const StudyCommandOptions& study, const SweepOptions& runner, std::ostream& out,
                    std::ostream& err);

struct StudyCollectOptions {
    std::string dir;
    std::string plot;  // PNG path; empty: no plot
};

// Reads the runs of the folder, runs the further reference candidates the search needs,
// and prints the study's JSON (also DIR/results.json). Runs that are missing or failed
// are listed with their reason, and the status is then 1.
int studyCollect(const StudyCollectOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tomato::app
