// `tomato study SCENE --json [--plot FILE]`: error against run time for every cloth
// integrator, with and without the velocity filter (issue 3, item 6; thesis figs. 4.12,
// 4.13 ask the same question: which method gives a given accuracy fastest).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "app/commands.h"
#include "app/parallel_jobs.h"
#include "app/progress.h"
#include "app/study.h"
#include "core/error.h"
#include "core/timer.h"
#include "io/atomic_file.h"
#include "scene/cloth_builder.h"
#include "scene/scene_parser.h"

namespace tomato::app {

namespace {

Real rmsDistance(const Vec3Array& a, const Vec3Array& b) {
    Real sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]).squaredNorm();
    return std::sqrt(sum / Real(a.size()));
}

// The number of runs studyCloth makes, for the progress line: the reference, then per
// dt of the ladder 4 explicit integrators with and without the filter and 2 implicit.
int studyRunCount(const StudyOptions& opt) {
    return 1 + 10 * (opt.ladder_high - opt.ladder_low + 1);
}

}  // namespace

StudyRun simulateCloth(const SceneDesc& scene, const ClothDesc& desc, const cloth::ClothMesh& mesh,
                       const cloth::IntegratorSettings& settings, Real duration) {
    ClothDesc d = desc;
    d.integrator = settings;
    cloth::Cloth c = buildCloth(d, mesh);
    StudyRun run;
    run.settings = settings;
    const long long n = std::max<long long>(1, std::llround(duration / settings.dt));
    const Real h = duration / Real(n);
    run.dt = h;
    Stopwatch wall;
    for (long long s = 0; s < n; ++s) {
        if (!c.step(h, scene.gravity)) {
            run.stable = false;
            break;
        }
    }
    run.seconds = wall.seconds();
    if (run.stable) run.positions = c.positions();
    return run;
}

StudyResult studyCloth(const SceneDesc& scene, const ClothDesc& desc, const StudyOptions& opt,
                       Progress* progress) {
    StudyResult result;
    result.cloth = desc.name;
    result.duration = opt.duration > 0 ? opt.duration : scene.duration;
    const cloth::ClothMesh mesh = buildClothMesh(scene, desc);

    // The ladder is anchored at the predicted explicit limit, so it spans stable and
    // unstable explicit runs and shows where implicit methods take over.
    cloth::IntegratorSettings probe = desc.integrator;
    probe.kind = cloth::IntegratorKind::SymplecticEuler;
    probe.filter = 0;
    ClothDesc pd = desc;
    pd.integrator = probe;
    const Real dt0 = buildCloth(pd, mesh).predictedMaxDt();
    result.dt_anchor = dt0;
    std::vector<Real> ladder;
    for (int k = opt.ladder_low; k <= opt.ladder_high; ++k) ladder.push_back(dt0 * std::ldexp(1.0, k));

    // Job 0 is the reference, the longest run, so it starts first; the others are the
    // ladder in report order.
    std::vector<cloth::IntegratorSettings> settings;
    cloth::IntegratorSettings ref = desc.integrator;
    ref.kind = cloth::IntegratorKind::RK4;
    ref.filter = 0;
    ref.dt = ladder.front() / opt.reference_divisor;
    settings.push_back(ref);
    using cloth::IntegratorKind;
    const IntegratorKind kinds[] = {IntegratorKind::ForwardEuler, IntegratorKind::SymplecticEuler,
                                    IntegratorKind::Verlet,       IntegratorKind::RK4,
                                    IntegratorKind::BackwardEuler, IntegratorKind::BDF2};
    for (IntegratorKind kind : kinds) {
        std::vector<Real> lambdas{0};
        // The filter is for explicit integrators (sec. 4.4.2); implicit ones filter
        // already through the linear solve.
        if (!cloth::isImplicit(kind)) lambdas.push_back(opt.lambda);
        for (Real lambda : lambdas)
            for (Real dt : ladder) {
                cloth::IntegratorSettings s = desc.integrator;
                s.kind = kind;
                s.filter = lambda;
                s.dt = dt;
                settings.push_back(s);
            }
    }

    std::vector<StudyRun> runs(settings.size());
    runJobs(
        opt.jobs, int(settings.size()),
        [&](int i) {
            runs[i] = simulateCloth(scene, desc, mesh, settings[i], result.duration);
            if (i == 0 && !runs[0].stable)
                throw InstabilityError("the RK4 reference run of cloth \"" + desc.name +
                                       "\" went unstable at dt = " + std::to_string(ref.dt) +
                                       " s; the scene is too stiff to study");
        },
        [&](int i) {
            if (!progress) return;
            const auto& s = settings[i];
            std::ostringstream label;
            label.precision(3);
            label << (i == 0 ? "reference " : "") << cloth::toString(s.kind);
            if (s.filter > 0) label << " lambda " << s.filter;
            label << " dt " << s.dt;
            progress->done(label.str());
        });

    result.reference = std::move(runs[0]);
    for (std::size_t i = 1; i < runs.size(); ++i) {
        StudyRun& run = runs[i];
        if (run.stable) run.error = rmsDistance(run.positions, result.reference.positions);
        run.positions.clear();
        result.runs.push_back(std::move(run));
    }
    return result;
}

nlohmann::json toJson(const StudyResult& r) {
    auto num = [](Real v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    nlohmann::json j;
    j["cloth"] = r.cloth;
    j["duration"] = r.duration;
    j["dt_anchor"] = num(r.dt_anchor);
    j["reference"] = {{"integrator", std::string(cloth::toString(r.reference.settings.kind))},
                      {"lambda", r.reference.settings.filter},
                      {"dt", r.reference.dt},
                      {"seconds", r.reference.seconds}};
    j["runs"] = nlohmann::json::array();
    for (const StudyRun& run : r.runs)
        j["runs"].push_back({{"integrator", std::string(cloth::toString(run.settings.kind))},
                             {"lambda", run.settings.filter},
                             {"dt", run.dt},
                             {"error", run.stable ? num(run.error) : nlohmann::json(nullptr)},
                             {"seconds", run.seconds},
                             {"stable", run.stable}});
    return j;
}

int studyScene(const StudyCommandOptions& opt, std::ostream& out, std::ostream& err) {
    SceneDesc scene;
    try {
        scene = parseSceneFile(opt.scene);
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }
    if (scene.cloths.empty()) {
        err << opt.scene << ": error: `study` compares cloth integrators, but the scene has no cloth\n";
        return kBadInput;
    }
    const ClothDesc* desc = &scene.cloths.front();
    if (!opt.cloth.empty()) {
        desc = nullptr;
        for (const auto& c : scene.cloths)
            if (c.name == opt.cloth) desc = &c;
        if (!desc) {
            err << opt.scene << ": error: no cloth named \"" << opt.cloth << "\" in the scene\n";
            return kBadInput;
        }
    }
    if (opt.study.jobs < 1) {
        err << "error: --jobs must be >= 1 (the number of runs side by side), got "
            << opt.study.jobs << '\n';
        return kBadInput;
    }
    StudyResult result;
    try {
        Progress progress(err, opt.progress, "study of cloth \"" + desc->name + "\"",
                          studyRunCount(opt.study));
        result = studyCloth(scene, *desc, opt.study, &progress);
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    } catch (const InstabilityError& e) {
        err << "unstable: " << e.what() << '\n';
        return kUnstable;
    }
    const nlohmann::json j = toJson(result);
    out << j.dump(2) << '\n';
    if (!opt.plot.empty()) {
        // The plot is drawn by matplotlib (python3-matplotlib) from the JSON.
        const std::string json_path = opt.plot + ".json";
        io::writeFileAtomically(json_path, [&](std::ostream& o) { o << j.dump(); });
        const std::string script = std::string(TOMATO_SCRIPT_DIR) + "/plot_study.py";
        // Debian's interpreter first: matplotlib comes from python3-matplotlib, which a
        // python3 earlier on PATH (pyenv, a venv) may not see.
        const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
        const std::string cmd = python + " '" + script + "' '" + json_path + "' '" + opt.plot + "'";
        const int rc = std::system(cmd.c_str());
        std::filesystem::remove(json_path);
        if (rc != 0) {
            err << "error: plotting failed (" << cmd << "); is python3-matplotlib installed?\n";
            return kFailure;
        }
    }
    return kOk;
}

}  // namespace tomato::app
