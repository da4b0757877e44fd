// The task folder and runners of `tomato sweep` and `tomato study --runner`
// (app/sweep_folder.h).
#include "app/sweep_folder.h"

#include <algorithm>
#include <fstream>
#include <ostream>
#include <sstream>

#include "app/child_process.h"
#include "app/commands.h"
#include "app/parallel_jobs.h"
#include "app/sweep.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "scene/scene_writer.h"

namespace tomato::app {

namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& path, const std::string& text) {
    io::writeFileAtomically(path.string(), [&](std::ostream& o) { o << text; });
}

// Every file the scene reads, so the folder can copy them into DIR/assets and point the
// variants at the copies.
std::vector<std::string*> assetFields(SceneDesc& s) {
    std::vector<std::string*> out;
    for (ClothDesc& c : s.cloths) {
        if (c.shape == ClothShape::Mesh) out.push_back(&c.mesh);
        out.push_back(&c.texture), out.push_back(&c.maps.file);
    }
    for (ObstacleDesc& o : s.obstacles) {
        if (o.shape == ObstacleShape::Mesh) out.push_back(&o.mesh);
        out.push_back(&o.maps.file), out.push_back(&o.texture);
    }
    std::vector<std::string*> used;
    for (std::string* f : out)
        if (!f->empty()) used.push_back(f);
    return used;
}

// A comment line of a generated file: one line, whatever the text holds.
std::string commentLine(std::string text) {
    std::replace(text.begin(), text.end(), '\n', ' ');
    std::replace(text.begin(), text.end(), '\r', ' ');
    return "# " + text + "\n";
}

std::string taskCommand(const SweepOptions& o, const fs::path& dir, const std::string& id) {
    const fs::path run = dir / "runs" / id;
    std::string cmd = shellQuote(o.tomato) + " run " +
                      shellQuote((dir / "variants" / (id + ".tomato")).string()) + " --resume " +
                      shellQuote(run.string()) + " --confine " + shellQuote(dir.string()) +
                      " --threads " + std::to_string(o.threads) + " --quiet";
    if (o.checkpoint_every > 0) cmd += " --checkpoint-every " + std::to_string(o.checkpoint_every);
    return cmd + " >>" + shellQuote((run / "log.txt").string()) + " 2>&1";
}

// "1-30" or "1-4,7,9-10" for Slurm's --array.
std::string arraySpec(const std::vector<int>& indices) {
    std::string s;
    for (std::size_t i = 0; i < indices.size();) {
        std::size_t j = i;
        while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
        if (!s.empty()) s.push_back(',');
        s.append(std::to_string(indices[i]));
        if (j > i) s.push_back('-'), s.append(std::to_string(indices[j]));
        i = j + 1;
    }
    return s;
}

// The #SBATCH lines every job of the folder has: resources, requeue, output.
std::string sbatchResources(const SweepOptions& o, const std::string& job_name, const fs::path& dir,
                            const std::string& output) {
    std::ostringstream s;
    s << "#SBATCH --job-name=" << job_name << "\n"
      << "#SBATCH --time=" << o.time << "\n"
      << "#SBATCH --mem=" << o.mem << "\n"
      << "#SBATCH --cpus-per-task=" << o.threads << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --requeue\n"
      << "#SBATCH --open-mode=append\n"
      << "#SBATCH --output=" << sbatchPath((dir / "runs").string(), output) << "\n";
    if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
    return s.str();
}

std::string sbatchArrayScript(const SweepOptions& o, const fs::path& dir, const std::string& name,
                              const std::vector<int>& indices) {
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << commentLine("A Slurm job array of one task per variant of " + dir.string() + "/" + name +
                     ".json,")
      << "# written by `tomato " << name << " --runner slurm`. Each task resumes from its own\n"
      << "# checkpoint, so a requeued (preempted) task continues where it stopped.\n"
      << "#SBATCH --array=" << arraySpec(indices) << "\n"
      << sbatchResources(o, "tomato-" + name, dir, "slurm-%A_%a.out") << "set -u\n"
      << "id=$(printf '%04d' \"$SLURM_ARRAY_TASK_ID\")\n"
      << "mkdir -p " << shellQuote((dir / "runs").string()) << "/\"$id\"\n"
      << "exec " << shellQuote(o.tomato) << " run " << shellQuote((dir / "variants").string())
      << "/\"$id.tomato\" --resume " << shellQuote((dir / "runs").string()) << "/\"$id\" --confine "
      << shellQuote(dir.string()) << " --threads \"${SLURM_CPUS_PER_TASK:-1}\" --quiet";
    if (o.checkpoint_every > 0) s << " --checkpoint-every " << o.checkpoint_every;
    s << " >>" << shellQuote((dir / "runs").string()) << "/\"$id/log.txt\" 2>&1\n";
    return s.str();
}

}  // namespace

std::string sbatchPath(const std::string& folder, const std::string& file_pattern) {
    if (folder.find_first_of("\"\\\n\r") != std::string::npos)
        throw InputError("the path " + shellQuote(folder) +
                         " holds a double quote, a backslash or a line break, which no #SBATCH "
                         "line can hold; give a folder without them");
    std::string out(1, '"');
    for (char c : folder) c == '%' ? out.append("%%") : out.append(1, c);
    if (!file_pattern.empty()) out.append("/").append(file_pattern);
    out.push_back('"');
    return out;
}

std::string thisBinary() {
    std::error_code ec;
    return fs::canonical("/proc/self/exe", ec).string();
}

SweepFolder::SweepFolder(fs::path dir, std::string scene_file)
    : dir_(std::move(dir)), scene_file_(std::move(scene_file)) {}

fs::path SweepFolder::variantFile(int index) const {
    return dir_ / "variants" / (variantId(index) + ".tomato");
}

fs::path SweepFolder::runFolder(int index) const { return dir_ / "runs" / variantId(index); }

SceneDesc SweepFolder::withAbsoluteAssets(SceneDesc s) {
    for (std::string* f : assetFields(s)) {
        const std::string abs =
            fs::weakly_canonical(fs::absolute(resolveScenePath(s, *f))).string();
        if (!assets_.count(abs)) {
            std::string name = fs::path(abs).filename().string();
            for (const auto& [path, used] : assets_)
                if (used == name) name = std::to_string(assets_.size()) + "_" + name;
            assets_[abs] = name;
        }
        *f = abs;
    }
    return s;
}

void SweepFolder::create() const {
    fs::create_directories(dir_ / "variants");
    fs::create_directories(dir_ / "runs");
    if (!assets_.empty()) fs::create_directories(dir_ / "assets");
    for (const auto& [abs, name] : assets_)
        fs::copy_file(abs, dir_ / "assets" / name, fs::copy_options::overwrite_existing);
}

void SweepFolder::writeVariant(int index, SceneDesc s, const std::string& comment) const {
    for (std::string* f : assetFields(s)) {
        const auto it = assets_.find(*f);
        if (it != assets_.end()) *f = "../assets/" + it->second;
    }
    writeText(variantFile(index), commentLine(comment) + writeScene(s));
    fs::create_directories(runFolder(index));
}

int runSweepTaskHere(const fs::path& dir, int index, int checkpoint_every, int threads) {
    const std::string id = variantId(index);
    RunOptions r;
    r.scene = (dir / "variants" / (id + ".tomato")).string();
    r.resume = (dir / "runs" / id).string();
    r.confine = dir.string();
    r.checkpoint_every = checkpoint_every;
    r.threads = threads;
    r.quiet = true;
    std::ostringstream log;
    const int status = runScene(r, log, log);
    std::ofstream(dir / "runs" / id / "log.txt", std::ios::app) << log.str();
    return status;
}

std::string slurmJobScript(const SweepOptions& o, const fs::path& dir, const std::string& name,
                           const std::string& command) {
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << commentLine("One Slurm job of " + dir.string() + ", written by `tomato --runner slurm`.")
      << sbatchResources(o, "tomato-" + name, dir, "slurm-" + name + "-%j.out") << "set -u\n"
      << "exec " << command << "\n";
    return s.str();
}

int runSweepTasks(const SweepOptions& o, const fs::path& dir, const std::vector<int>& indices,
                  const std::string& name, std::string& job, std::ostream& out, std::ostream& err) {
    const int count = int(indices.size());
    if (o.runner == "local") {
        if (o.dry_run) {
            if (!o.quiet) out << name << ": " << count << " task(s) written (not run)\n";
            return kOk;
        }
        std::vector<int> status(std::size_t(count), kOk);
        runJobs(o.jobs, count, [&](int i) {
            status[std::size_t(i)] =
                runSweepTaskHere(dir, indices[std::size_t(i)], o.checkpoint_every, o.threads);
        });
        int failed = 0, unstable = 0;
        for (int s : status) failed += s != kOk, unstable += s == kUnstable;
        if (!o.quiet)
            out << name << ": " << count - failed << " of " << count << " run(s) ok"
                << (unstable ? ", " + std::to_string(unstable) + " unstable" : std::string())
                << '\n';
        return failed ? kFailure : kOk;
    }
    if (o.runner == "parallel") {
        std::string jobs;
        for (int i : indices) jobs += taskCommand(o, dir, variantId(i)) + "\n";
        const fs::path file = dir / (name + ".jobs");
        writeText(file, jobs);
        if (o.dry_run) {
            if (!o.quiet) out << name << ": wrote " << file.string() << " (not run)\n";
            return kOk;
        }
        const int rc =
            runProgram({"parallel", "--will-cite", "--jobs", std::to_string(o.jobs), "--joblog",
                        (dir / (name + ".joblog")).string(), "-a", file.string()});
        if (rc == 127) {
            err << "error: cannot run GNU parallel (Debian package `parallel`); the task lines are "
                   "in "
                << file.string() << '\n';
            return kFailure;
        }
        if (!o.quiet)
            out << name << ": parallel finished ("
                << (rc == 0 ? "all ok" : std::to_string(rc) + " failed") << ")\n";
        return rc == 0 ? kOk : kFailure;
    }
    // slurm
    const fs::path script = dir / (name + ".sbatch");
    writeText(script, sbatchArrayScript(o, dir, name, indices));
    std::error_code ec;
    fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add, ec);
    if (o.dry_run) {
        if (!o.quiet) out << name << ": wrote " << script.string() << " (not submitted)\n";
        return kOk;
    }
    std::string reply;
    const int rc = runProgram({o.sbatch, "--parsable", script.string()}, &reply);
    while (!reply.empty() && (reply.back() == '\n' || reply.back() == '\r')) reply.pop_back();
    if (rc != 0) {
        err << "error: " << o.sbatch << " failed (status " << rc << ")"
            << (reply.empty() ? "" : ": " + reply) << "; the job array is in " << script.string()
            << '\n';
        return kFailure;
    }
    // --parsable prints "jobid" or "jobid;cluster".
    job = reply.substr(0, reply.find(';'));
    if (!o.quiet)
        out << name << ": submitted job array " << job << " (" << count << " tasks); `squeue -j "
            << job << "` shows it\n";
    return kOk;
}

}  // namespace tomato::app
