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

#include "app/commands.h"
#include "app/sweep.h"
#include "app/sweep_command.h"
#include "app/sweep_folder.h"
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
    if (o.tomato.empty()) o.tomato = thisBinary();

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
    std::vector<SweepSetting> settings;
    SweepFolder folder(dir, fs::absolute(o.scene).string());
    try {
        const SceneDesc base = folder.withAbsoluteAssets(parseSceneFile(o.scene));
        for (const std::string& s : o.sets) settings.push_back(parseSweepSetting(s));
        variants = expandSweep(writeScene(base), fs::absolute(o.scene).string(), settings);
        if (o.runner == "slurm") sbatchPath(dir.string());  // refuses what sbatch cannot read
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }

    // The folder: assets, variants (pointing at ../assets), run folders, the manifest.
    nlohmann::json manifest;
    try {
        folder.create();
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
            std::string comment = "Variant " + id + " of the sweep in " + dir.string() + ":";
            for (const auto& [path, value] : v.parameters) comment += " " + path + "=" + value;
            folder.writeVariant(v.index, parseSceneString(v.text, fs::absolute(o.scene).string()),
                                comment);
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

    std::vector<int> indices;
    for (int i = 1; i <= count; ++i) indices.push_back(i);
    std::string job;
    int rc = kFailure;
    try {
        rc = runSweepTasks(o, dir, indices, "sweep", job, out, err);
    } catch (const std::exception& e) {
        err << "error: cannot run the sweep in " << dir.string() << ": " << e.what() << '\n';
        return kFailure;
    }
    if (!job.empty()) {
        manifest["slurm_job"] = job;
        writeText(dir / "sweep.json", manifest.dump(2) + "\n");
    }
    if (!o.quiet && !o.dry_run && (rc == kOk || o.runner != "slurm"))
        out << "sweep: `tomato sweep collect " << dir.string() << "` merges the reports\n";
    return rc;
}

}  // namespace tomato::app
