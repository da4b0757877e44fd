// `tomato study --runner` and `tomato study collect` (app/study_runner.h).
#include "app/study_runner.h"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "app/child_process.h"
#include "app/commands.h"
#include "app/sweep.h"
#include "app/sweep_folder.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "scene/checkpoint.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::app {

namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& path, const std::string& text) {
    io::writeFileAtomically(path.string(), [&](std::ostream& o) { o << text; });
}

std::string readText(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The scene of one study run: the studied cloth alone with `settings`, dt the step the
// in-process study takes (studyStep), one frame of the study's duration (so the World's
// sub-steps are that step), nothing written but the checkpoint and report.
SceneDesc studyVariant(const SceneDesc& base, const ClothDesc& cloth,
                       const cloth::IntegratorSettings& settings, Real duration) {
    SceneDesc v = base;
    v.cloths = {cloth};
    v.cloths[0].integrator = settings;
    v.cloths[0].integrator.dt = studyStep(duration, settings.dt);
    v.cloths[0].integrator.on_instability = cloth::OnInstability::Stop;
    v.fluids.clear();
    v.obstacles.clear();
    v.duration = duration;
    v.fps = 1 / duration;
    v.output.obj = v.output.ply = v.output.png = v.output.rib = v.output.surface = false;
    return v;
}

std::string describe(const cloth::IntegratorSettings& s) {
    std::ostringstream d;
    d << std::setprecision(17) << cloth::toString(s.kind) << " lambda " << s.filter << " dt "
      << s.dt;
    return d.str();
}

nlohmann::json variantEntry(int index, const std::string& role, int halving,
                            const cloth::IntegratorSettings& s) {
    const std::string id = variantId(index);
    nlohmann::json v = {{"index", index},
                        {"id", id},
                        {"file", "variants/" + id + ".tomato"},
                        {"run", "runs/" + id},
                        {"role", role},
                        {"integrator", std::string(cloth::toString(s.kind))},
                        {"lambda", s.filter},
                        {"dt", s.dt},
                        {"tolerance", cloth::isImplicit(s.kind) ? s.cg_tolerance : 0.0}};
    if (role == "reference") v["halving"] = halving;
    return v;
}

// One task's outcome, read from its folder.
struct TaskOutcome {
    std::string status;  // ok, unstable: done; error, failed, missing: not usable
    std::string reason;
    StudyRun run;
};

std::string lastLogLine(const fs::path& log) {
    std::istringstream in(readText(log));
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    if (last.size() > 300) last = last.substr(0, 300) + "...";
    return last;
}

TaskOutcome readTask(const fs::path& dir, int index) {
    const std::string id = variantId(index);
    const fs::path run = dir / "runs" / id, variant = dir / "variants" / (id + ".tomato");
    TaskOutcome t;
    std::error_code ec;
    if (!fs::exists(run / "report.json", ec)) {
        const std::string log = fs::exists(run / "log.txt", ec) ? lastLogLine(run / "log.txt") : "";
        if (log.find("error") != std::string::npos) {
            t.status = "failed", t.reason = log;
        } else {
            t.status = "missing";
            t.reason = fs::exists(run / "checkpoint.bin", ec)
                           ? "no report.json yet; checkpoint.bin present (still running, or "
                             "interrupted: resume it)"
                           : "no report.json (not run yet, or still running)";
        }
        return t;
    }
    nlohmann::json report;
    try {
        report = nlohmann::json::parse(readText(run / "report.json"));
    } catch (const std::exception&) {
        t.status = "failed", t.reason = "report.json is not valid JSON";
        return t;
    }
    t.status = report.value("status", "error");
    if (t.status != "ok" && t.status != "unstable") {
        t.reason = report.value("message", "");
        return t;
    }
    try {
        const SceneDesc scene = parseSceneFile(variant.string());
        t.run.settings = scene.cloths.at(0).integrator;
        t.run.dt = t.run.settings.dt;
        t.run.tolerance = cloth::isImplicit(t.run.settings.kind) ? t.run.settings.cg_tolerance : 0;
        // The stepping time, as the in-process study measures it: the cloth stage.
        t.run.seconds = report.value("wall_seconds", 0.0);
        for (const auto& s : report.value("stages", nlohmann::json::array()))
            if (s.value("name", "") == "cloth" && s["seconds"].is_number())
                t.run.seconds = s["seconds"].get<double>();
        t.run.stable = t.status == "ok";
        if (t.run.stable) {
            const fs::path ck = run / "checkpoint.bin";
            World world(scene);
            RunProgress progress;
            decodeCheckpoint(readCheckpointBytes(ck.string()), ck.string(), world, progress);
            if (world.frame() != scene.frameCount())
                throw std::runtime_error(ck.string() + " is not the run's last frame");
            t.run.positions = world.cloths().front().cloth().positions();
        }
    } catch (const std::exception& e) {
        t.status = "failed";
        t.reason = std::string("its final state cannot be read: ") + e.what();
    }
    return t;
}

nlohmann::json readManifest(const fs::path& dir) {
    nlohmann::json m = nlohmann::json::parse(readText(dir / "study.json"));
    if (!m.contains("variants") || !m["variants"].is_array() || !m.contains("ladder_runs"))
        throw std::runtime_error("no variants or ladder_runs");
    return m;
}

}  // namespace

int studyWithRunner(const StudyCommandOptions& opt, const SweepOptions& runner_in,
                    std::ostream& out, std::ostream& err) {
    SweepOptions o = runner_in;
    // One frame: its checkpoint, after it, holds the final state the analysis reads.
    o.checkpoint_every = 1;
    if (o.tomato.empty()) o.tomato = thisBinary();
    if (o.out_dir.empty()) {
        err << "error: --runner needs --out DIR, the study folder\n";
        return kBadInput;
    }
    if (o.jobs < 1 || o.threads < 1) {
        err << "error: --jobs and --threads must be >= 1\n";
        return kBadInput;
    }
    const fs::path dir = fs::weakly_canonical(fs::absolute(o.out_dir));
    std::error_code ec;
    if (fs::exists(dir / "study.json", ec) || fs::exists(dir / "variants", ec)) {
        err << "error: --out " << std::quoted(dir.string())
            << " already holds a study or sweep; give a new folder (or collect this one with "
               "`tomato study collect`)\n";
        return kBadInput;
    }
    SweepFolder folder(dir, fs::absolute(opt.scene).string());
    SceneDesc base;
    const ClothDesc* desc = nullptr;
    StudyPlan plan;
    try {
        base = folder.withAbsoluteAssets(parseSceneFile(opt.scene));
        desc = studiedCloth(base, opt, err);
        if (!desc) return kBadInput;
        plan = planStudy(base, *desc, opt.study);
        if (o.runner == "slurm") sbatchPath(dir.string());  // refuses what sbatch cannot read
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }

    // Variants 1..L: the ladder in the in-process order; L + 1: the reference's first
    // candidate, RK4 at half the step of the ladder's smallest RK4 run.
    const int ladder = int(plan.settings.size());
    cloth::IntegratorSettings reference;
    bool have_rk4 = false;
    for (const auto& s : plan.settings)
        if (s.kind == cloth::IntegratorKind::RK4 && s.filter == 0 &&
            (!have_rk4 || s.dt < reference.dt))
            reference = s, have_rk4 = true;
    reference.dt = studyStep(plan.duration, reference.dt) / 2;

    nlohmann::json manifest;
    try {
        folder.create();
        manifest["scene"] = fs::absolute(opt.scene).string();
        manifest["cloth"] = desc->name;
        manifest["duration"] = plan.duration;
        manifest["dt_anchor"] = plan.dt_anchor;
        manifest["ladder_low"] = opt.study.ladder_low;
        manifest["ladder_high"] = opt.study.ladder_high;
        manifest["max_reference_halvings"] = opt.study.max_reference_halvings;
        manifest["lambda"] = opt.study.lambda;
        manifest["ladder_runs"] = ladder;
        manifest["runner"] = o.runner;
        manifest["checkpoint_every"] = o.checkpoint_every;
        manifest["threads"] = o.threads;
        manifest["confine"] = dir.string();
        manifest["tomato"] = o.tomato;
        manifest["variants"] = nlohmann::json::array();
        for (int i = 0; i <= ladder; ++i) {
            const bool ref = i == ladder;
            const cloth::IntegratorSettings& s = ref ? reference : plan.settings[std::size_t(i)];
            const SceneDesc v = studyVariant(base, *desc, s, plan.duration);
            const cloth::IntegratorSettings& written = v.cloths[0].integrator;
            folder.writeVariant(i + 1, v,
                                std::string(ref ? "Reference candidate 1" : "Ladder run") +
                                    " of the study in " + dir.string() + ": " + describe(written));
            manifest["variants"].push_back(
                variantEntry(i + 1, ref ? "reference" : "ladder", 1, written));
        }
        writeText(dir / "study.json", manifest.dump(2) + "\n");
    } catch (const std::exception& e) {
        err << "error: cannot write the study folder " << dir.string() << ": " << e.what() << '\n';
        return kFailure;
    }
    err << "study: " << ladder + 1 << " run(s) of cloth \"" << desc->name << "\" in "
        << (dir / "variants").string() << '\n';

    std::vector<int> indices;
    for (int i = 1; i <= ladder + 1; ++i) indices.push_back(i);
    std::string job;
    int rc = kFailure;
    try {
        rc = runSweepTasks(o, dir, indices, "study", job, err, err);
    } catch (const std::exception& e) {
        err << "error: cannot run the study in " << dir.string() << ": " << e.what() << '\n';
        return kFailure;
    }
    if (o.runner != "slurm") {
        // Unstable ladder runs are part of a study (their tasks exit 3): collect says
        // which runs, if any, really failed.
        if (o.dry_run) {
            err << "study: run the tasks, then `tomato study collect " << dir.string() << "`\n";
            return kOk;
        }
        StudyCollectOptions c;
        c.dir = dir.string();
        c.plot = opt.plot;
        return studyCollect(c, out, err);
    }
    if (rc != kOk) return rc;
    // The collect step: one job after the array, whatever its tasks' status (afterany:
    // unstable runs exit 3, which Slurm counts as failed).
    std::string collect = shellQuote(o.tomato) + " study collect " + shellQuote(dir.string());
    if (!opt.plot.empty()) collect += " --plot " + shellQuote(fs::absolute(opt.plot).string());
    const fs::path script = dir / "study-collect.sbatch";
    writeText(script, slurmJobScript(o, dir, "study-collect", collect));
    fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add, ec);
    if (o.dry_run) {
        err << "study: wrote " << script.string()
            << " (not submitted); submit it with `sbatch --dependency=afterany:JOB` after the "
               "array, or run `tomato study collect "
            << dir.string() << "` once the array is done\n";
        return kOk;
    }
    std::string reply;
    const int crc = runProgram(
        {o.sbatch, "--parsable", "--dependency=afterany:" + job, script.string()}, &reply);
    while (!reply.empty() && (reply.back() == '\n' || reply.back() == '\r')) reply.pop_back();
    manifest["slurm_job"] = job;
    if (crc != 0) {
        writeText(dir / "study.json", manifest.dump(2) + "\n");
        err << "error: " << o.sbatch << " of the collect step failed (status " << crc << ")"
            << (reply.empty() ? "" : ": " + reply) << "; run `tomato study collect " << dir.string()
            << "` once job " << job << " is done\n";
        return kFailure;
    }
    const std::string collect_job = reply.substr(0, reply.find(';'));
    manifest["slurm_collect_job"] = collect_job;
    writeText(dir / "study.json", manifest.dump(2) + "\n");
    err << "study: submitted the collect step as job " << collect_job << " (after " << job
        << "); it writes " << (dir / "results.json").string() << '\n';
    return kOk;
}

int studyCollect(const StudyCollectOptions& o, std::ostream& out, std::ostream& err) {
    const fs::path dir = fs::weakly_canonical(fs::absolute(o.dir));
    nlohmann::json manifest;
    try {
        manifest = readManifest(dir);
    } catch (const std::exception& e) {
        err << "error: " << (dir / "study.json").string() << " is missing or not a study manifest ("
            << e.what() << "); give the --out folder of `tomato study --runner`\n";
        return kBadInput;
    }
    const int ladder = manifest["ladder_runs"].get<int>();
    const int checkpoint_every = manifest.value("checkpoint_every", 1);
    const int threads = manifest.value("threads", 1);

    // The first ladder + 1 tasks are the submitted ones: each must have finished.
    std::vector<StudyRun> runs;
    std::vector<std::string> not_done;
    TaskOutcome first_reference;
    for (int i = 1; i <= ladder + 1; ++i) {
        TaskOutcome t = readTask(dir, i);
        if (t.status != "ok" && t.status != "unstable")
            not_done.push_back(variantId(i) + " " + t.status + ": " + t.reason);
        else if (i <= ladder)
            runs.push_back(std::move(t.run));
        else
            first_reference = std::move(t);
    }
    if (!not_done.empty()) {
        err << "study collect: " << not_done.size() << " of " << ladder + 1
            << " run(s) are not done, so there is nothing to analyse yet:\n";
        for (const std::string& line : not_done) err << "  " << line << '\n';
        return kFailure;
    }

    StudyPlan plan;
    plan.duration = manifest["duration"].get<double>();
    plan.dt_anchor = manifest["dt_anchor"].get<double>();
    StudyOptions opt;
    opt.max_reference_halvings =
        manifest.value("max_reference_halvings", opt.max_reference_halvings);
    StudyResult result;
    try {
        result = finishStudy(
            plan, manifest.value("cloth", ""), std::move(runs),
            [&](int halving, const cloth::IntegratorSettings& ref) -> StudyRun {
                if (halving == 1) return std::move(first_reference.run);
                const int index = ladder + halving;
                std::error_code ec;
                if (!fs::exists(dir / "variants" / (variantId(index) + ".tomato"), ec)) {
                    // The next candidate: the first one's scene at this dt.
                    SceneDesc v = parseSceneFile(
                        (dir / "variants" / (variantId(ladder + 1) + ".tomato")).string());
                    v.cloths[0].integrator.dt = studyStep(plan.duration, ref.dt);
                    SweepFolder folder(dir, "");
                    folder.writeVariant(index, v,
                                        "Reference candidate " + std::to_string(halving) +
                                            " of the study in " + dir.string() + ": " +
                                            describe(v.cloths[0].integrator));
                    manifest["variants"].push_back(
                        variantEntry(index, "reference", halving, v.cloths[0].integrator));
                    writeText(dir / "study.json", manifest.dump(2) + "\n");
                }
                TaskOutcome t = readTask(dir, index);
                if (t.status == "missing") {
                    err << "study collect: reference candidate " << halving << " ("
                        << variantId(index) << ") runs here\n";
                    runSweepTaskHere(dir, index, checkpoint_every, threads);
                    t = readTask(dir, index);
                }
                if (t.status != "ok" && t.status != "unstable")
                    throw std::runtime_error("reference candidate " + variantId(index) + " " +
                                             t.status + ": " + t.reason);
                return std::move(t.run);
            },
            opt);
    } catch (const InstabilityError& e) {
        err << "unstable: " << e.what() << '\n';
        return kUnstable;
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    } catch (const std::exception& e) {
        err << "error: " << e.what() << '\n';
        return kFailure;
    }
    const nlohmann::json j = toJson(result);
    try {
        writeText(dir / "results.json", j.dump(2) + "\n");
    } catch (const std::exception& e) {
        err << "error: cannot write " << (dir / "results.json").string() << ": " << e.what()
            << '\n';
        return kFailure;
    }
    out << j.dump(2) << '\n';
    return o.plot.empty() ? kOk : plotStudy(j, o.plot, err);
}

}  // namespace tomato::app
