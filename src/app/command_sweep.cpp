// `tomato sweep SCENE --set ... --out DIR` (app/sweep_command.h): expansion, the
// self-contained sweep folder, and the three runners.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "app/child_process.h"
#include "app/commands.h"
#include "app/parallel_jobs.h"
#include "app/sweep.h"
#include "app/sweep_command.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "scene/scene_parser.h"
#include "scene/scene_writer.h"

namespace tomato::app {

namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& path, const std::string& text) {
    io::writeFileAtomically(path.string(), [&](std::ostream& o) { o << text; });
}

// Every file the scene reads, by (object, field), so the sweep can copy them into
// DIR/assets and point the variants at the copies.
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

// The scene with every asset path made absolute (resolved against its file), so that
// variants read the same files wherever they are parsed from; `assets` maps each
// absolute path to its name under DIR/assets.
SceneDesc absoluteAssets(SceneDesc s, std::map<std::string, std::string>& assets) {
    for (std::string* f : assetFields(s)) {
        const std::string abs =
            fs::weakly_canonical(fs::absolute(resolveScenePath(s, *f))).string();
        if (!assets.count(abs)) {
            // Distinct names even for two files of one name in different folders.
            std::string name = fs::path(abs).filename().string();
            for (const auto& [path, used] : assets)
                if (used == name) name = std::to_string(assets.size()) + "_" + name;
            assets[abs] = name;
        }
        *f = abs;
    }
    return s;
}

std::string taskCommand(const SweepOptions& o, const fs::path& dir, const std::string& id,
                        const std::string& threads) {
    const fs::path run = dir / "runs" / id;
    std::string cmd = shellQuote(o.tomato) + " run " +
                      shellQuote((dir / "variants" / (id + ".tomato")).string()) + " --resume " +
                      shellQuote(run.string()) + " --confine " + shellQuote(dir.string()) +
                      " --threads " + threads + " --quiet";
    if (o.checkpoint_every > 0) cmd += " --checkpoint-every " + std::to_string(o.checkpoint_every);
    return cmd;
}

std::string sbatchScript(const SweepOptions& o, const fs::path& dir, int count) {
    std::ostringstream s;
    s << "#!/bin/bash\n"
      << "# A Slurm job array of one task per variant of " << dir.string() << "/sweep.json,\n"
      << "# written by `tomato sweep --runner slurm`. Each task resumes from its own checkpoint,\n"
      << "# so a requeued (preempted) task continues where it stopped.\n"
      << "#SBATCH --job-name=tomato-sweep\n"
      << "#SBATCH --array=1-" << count << "\n"
      << "#SBATCH --time=" << o.time << "\n"
      << "#SBATCH --mem=" << o.mem << "\n"
      << "#SBATCH --cpus-per-task=" << o.threads << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --requeue\n"
      << "#SBATCH --open-mode=append\n"
      << "#SBATCH --output=" << (dir / "runs" / "slurm-%A_%a.out").string() << "\n";
    if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
    s << "set -u\n"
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

int sweepCommand(const SweepOptions& opt_in, std::ostream& out, std::ostream& err) {
    SweepOptions o = opt_in;
    if (o.runner != "local" && o.runner != "parallel" && o.runner != "slurm") {
        err << "error: --runner must be local, parallel or slurm, got '" << o.runner << "'\n";
        return kBadInput;
    }
    if (o.jobs < 1 || o.threads < 1 || o.checkpoint_every < 0) {
        err << "error: --jobs and --threads must be >= 1 and --checkpoint-every >= 0\n";
        return kBadInput;
    }
    if (o.sets.empty()) {
        err << "error: give at least one --set PATH=V1,V2,... (e.g. --set "
               "cloth.hanky.stretch=1000,2000)\n";
        return kBadInput;
    }
    if (o.out_dir.empty()) {
        err << "error: give --out DIR, the sweep folder\n";
        return kBadInput;
    }
    if (o.tomato.empty()) {
        std::error_code ec;
        o.tomato = fs::canonical("/proc/self/exe", ec).string();
    }

    // Everything that can refuse the input happens before DIR is touched.
    const fs::path dir = fs::weakly_canonical(fs::absolute(o.out_dir));
    std::error_code ec;
    if (fs::exists(dir / "sweep.json", ec) || fs::exists(dir / "variants", ec)) {
        err << "error: --out " << std::quoted(dir.string())
            << " already holds a sweep; give a new folder (or collect this one with `tomato "
               "sweep collect`)\n";
        return kBadInput;
    }
    std::vector<SweepVariant> variants;
    std::map<std::string, std::string> assets;
    std::vector<SweepSetting> settings;
    try {
        const SceneDesc base = absoluteAssets(parseSceneFile(o.scene), assets);
        for (const std::string& s : o.sets) settings.push_back(parseSweepSetting(s));
        variants = expandSweep(writeScene(base), fs::absolute(o.scene).string(), settings);
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }

    // The folder: assets, variants (pointing at ../assets), run folders, the manifest.
    nlohmann::json manifest;
    try {
        fs::create_directories(dir / "variants");
        fs::create_directories(dir / "runs");
        if (!assets.empty()) fs::create_directories(dir / "assets");
        for (const auto& [abs, name] : assets)
            fs::copy_file(abs, dir / "assets" / name, fs::copy_options::overwrite_existing);
        manifest["scene"] = fs::absolute(o.scene).string();
        manifest["parameters"] = nlohmann::json::array();
        for (const SweepSetting& s : settings) manifest["parameters"].push_back(s.path);
        manifest["runner"] = o.runner;
        manifest["checkpoint_every"] = o.checkpoint_every;
        manifest["threads"] = o.threads;
        manifest["confine"] = dir.string();
        manifest["tomato"] = o.tomato;
        manifest["variants"] = nlohmann::json::array();
        for (const SweepVariant& v : variants) {
            const std::string id = variantId(v.index);
            const fs::path file = dir / "variants" / (id + ".tomato");
            SceneDesc s = parseSceneString(v.text, fs::absolute(o.scene).string());
            for (std::string* f : assetFields(s)) *f = "../assets/" + assets.at(*f);
            std::string header = "# Variant " + id + " of the sweep in " + dir.string() + ":";
            for (const auto& [path, value] : v.parameters) header += " " + path + "=" + value;
            std::replace(header.begin(), header.end(), '\n', ' ');  // one comment line
            writeText(file, header + "\n" + writeScene(s));
            fs::create_directories(dir / "runs" / id);
            nlohmann::json params = nlohmann::json::object();
            for (const auto& [path, value] : v.parameters) params[path] = value;
            manifest["variants"].push_back({{"index", v.index},
                                            {"id", id},
                                            {"file", "variants/" + id + ".tomato"},
                                            {"run", "runs/" + id},
                                            {"parameters", params}});
        }
        writeText(dir / "sweep.json", manifest.dump(2) + "\n");
    } catch (const std::exception& e) {
        err << "error: cannot write the sweep folder " << dir.string() << ": " << e.what() << '\n';
        return kFailure;
    }
    const int count = int(variants.size());
    if (!o.quiet)
        out << "sweep: " << count << " variant(s) in " << (dir / "variants").string() << '\n';

    if (o.runner == "local") {
        std::vector<int> status(std::size_t(count), kOk);
        runJobs(o.jobs, count, [&](int i) {
            const std::string id = variantId(i + 1);
            RunOptions r;
            r.scene = (dir / "variants" / (id + ".tomato")).string();
            r.resume = (dir / "runs" / id).string();
            r.confine = dir.string();
            r.checkpoint_every = o.checkpoint_every;
            r.threads = o.threads;
            r.quiet = true;
            std::ostringstream log;
            status[std::size_t(i)] = runScene(r, log, log);
            std::ofstream(dir / "runs" / id / "log.txt", std::ios::app) << log.str();
        });
        int failed = 0;
        for (int s : status) failed += s != kOk;
        if (!o.quiet)
            out << "sweep: " << count - failed << " of " << count
                << " run(s) ok; `tomato sweep collect " << dir.string()
                << "` merges their reports\n";
        return failed ? kFailure : kOk;
    }
    if (o.runner == "parallel") {
        std::string jobs;
        for (int i = 1; i <= count; ++i) {
            const std::string id = variantId(i);
            jobs += taskCommand(o, dir, id, std::to_string(o.threads)) + " >>" +
                    shellQuote((dir / "runs" / id / "log.txt").string()) + " 2>&1\n";
        }
        writeText(dir / "sweep.jobs", jobs);
        if (o.dry_run) {
            if (!o.quiet) out << "sweep: wrote " << (dir / "sweep.jobs").string() << " (not run)\n";
            return kOk;
        }
        const int rc =
            runProgram({"parallel", "--will-cite", "--jobs", std::to_string(o.jobs), "--joblog",
                        (dir / "parallel.joblog").string(), "-a", (dir / "sweep.jobs").string()});
        if (rc == 127) {
            err << "error: cannot run GNU parallel (Debian package `parallel`); the task lines are "
                   "in "
                << (dir / "sweep.jobs").string() << '\n';
            return kFailure;
        }
        if (!o.quiet)
            out << "sweep: parallel finished ("
                << (rc == 0 ? "all ok" : std::to_string(rc) + " failed")
                << "); `tomato sweep collect " << dir.string() << "` merges their reports\n";
        return rc == 0 ? kOk : kFailure;
    }
    // slurm
    writeText(dir / "sweep.sbatch", sbatchScript(o, dir, count));
    fs::permissions(dir / "sweep.sbatch", fs::perms::owner_exec, fs::perm_options::add, ec);
    if (o.dry_run) {
        if (!o.quiet)
            out << "sweep: wrote " << (dir / "sweep.sbatch").string() << " (not submitted)\n";
        return kOk;
    }
    std::string reply;
    const int rc = runProgram({o.sbatch, "--parsable", (dir / "sweep.sbatch").string()}, &reply);
    while (!reply.empty() && (reply.back() == '\n' || reply.back() == '\r')) reply.pop_back();
    if (rc != 0) {
        err << "error: " << o.sbatch << " failed (status " << rc << ")"
            << (reply.empty() ? "" : ": " + reply) << "; the job array is in "
            << (dir / "sweep.sbatch").string() << '\n';
        return kFailure;
    }
    // --parsable prints "jobid" or "jobid;cluster".
    const std::string job = reply.substr(0, reply.find(';'));
    manifest["slurm_job"] = job;
    writeText(dir / "sweep.json", manifest.dump(2) + "\n");
    if (!o.quiet)
        out << "sweep: submitted job array " << job << " (" << count << " tasks); `squeue -j "
            << job << "` shows it, `tomato sweep collect " << dir.string()
            << "` merges the reports\n";
    return kOk;
}

}  // namespace tomato::app
