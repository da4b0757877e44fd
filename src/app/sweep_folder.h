#pragma once
// The self-contained folder of independent `tomato run` tasks that `tomato sweep` and
// `tomato study --runner` share (docs/cluster.md), and the runners that execute its
// tasks. A folder holds
//   DIR/variants/NNNN.tomato   each task's scene, written by the scene writer
//   DIR/assets/                copies of the meshes, maps and textures they read
//   DIR/runs/NNNN/             each task's `tomato run` output
//   DIR/NAME.jobs              the task lines for GNU parallel (parallel runner)
//   DIR/NAME.sbatch            the Slurm job array (slurm runner)
// where NAME is `sweep` or `study`. Every task runs `tomato run DIR/variants/NNNN.tomato
// --resume DIR/runs/NNNN --confine DIR`, so a killed or requeued task continues, and
// every path a job file names is quoted for the shell (a DIR with spaces works).
#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "app/sweep_command.h"
#include "scene/scene_desc.h"

namespace tomato::app {

class SweepFolder {
  public:
    // `dir` absolute; `scene_file` the base scene (relative asset paths resolve against it).
    SweepFolder(std::filesystem::path dir, std::string scene_file);

    // The scene with every asset path made absolute, each remembered for copying into
    // DIR/assets (two files of one name in different folders get distinct names).
    SceneDesc withAbsoluteAssets(SceneDesc scene);
    // Creates DIR/variants, DIR/runs and DIR/assets with the copies.
    void create() const;
    // Writes DIR/variants/NNNN.tomato (its assets, absolute as withAbsoluteAssets made
    // them, pointing at ../assets) under a one-line comment, and creates DIR/runs/NNNN.
    void writeVariant(int index, SceneDesc scene, const std::string& comment) const;

    const std::filesystem::path& dir() const { return dir_; }
    std::filesystem::path variantFile(int index) const;
    std::filesystem::path runFolder(int index) const;

  private:
    std::filesystem::path dir_;
    std::string scene_file_;
    std::map<std::string, std::string> assets_;  // absolute path -> name under DIR/assets
};

// Runs the tasks `indices` (1-based, ascending) of the folder in `dir` with o.runner
// (local: in this process, o.jobs at a time; parallel: DIR/NAME.jobs through GNU
// parallel; slurm: DIR/NAME.sbatch, a job array, submitted with o.sbatch unless
// o.dry_run). `name` names the job files. For slurm, `job` receives the array's job id.
// Returns 0 when every task ran ok (slurm: when the array was submitted), 1 otherwise.
int runSweepTasks(const SweepOptions& o, const std::filesystem::path& dir,
                  const std::vector<int>& indices, const std::string& name, std::string& job,
                  std::ostream& out, std::ostream& err);

// One task in this process, exactly as the local runner runs it (its messages appended
// to its log.txt); returns its exit status.
int runSweepTaskHere(const std::filesystem::path& dir, int index, int checkpoint_every,
                     int threads);

// The text of a Slurm batch script of one job (not an array) that runs `command` (a
// shell line, already quoted) with the resources of `o`; its output goes to
// DIR/runs/slurm-NAME-%j.out.
std::string slurmJobScript(const SweepOptions& o, const std::filesystem::path& dir,
                           const std::string& name, const std::string& command);

// The output path of an #SBATCH line: `folder`/`file_pattern`, double-quoted (sbatch
// reads quotes in its directives), with each '%' of the folder doubled so that only the
// pattern's %A, %a, %j are replaced. Throws InputError for a folder that no #SBATCH line
// can hold (a double quote, a backslash, which turns Slurm's patterns off, or a line
// break in it).
std::string sbatchPath(const std::string& folder, const std::string& file_pattern = "");

// The default --tomato of tasks: this binary.
std::string thisBinary();

}  // namespace tomato::app
