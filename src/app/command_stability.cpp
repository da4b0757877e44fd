#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <sstream>

#include "app/commands.h"
#include "app/parallel_jobs.h"
#include "app/progress.h"
#include "app/stability_report.h"
#include "cloth/stability.h"
#include "core/error.h"
#include "scene/cloth_builder.h"
#include "scene/scene_parser.h"

namespace tomato::app {

namespace {
nlohmann::json num(Real v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The lambdas asked for, and the cloth's own filter if it has one.
std::vector<Real> analysedLambdas(const ClothDesc& desc, const StabilityOptions& opt) {
    std::vector<Real> lambdas = opt.lambdas;
    if (desc.integrator.filter > 0 &&
        std::find(lambdas.begin(), lambdas.end(), desc.integrator.filter) == lambdas.end())
        lambdas.push_back(desc.integrator.filter);
    return lambdas;
}

}  // namespace

nlohmann::json stabilityReport(const SceneDesc& scene, const ClothDesc& desc,
                               const StabilityOptions& opt, Progress* progress) {
    const cloth::ClothMesh mesh = buildClothMesh(scene, desc);
    const cloth::Cloth c = buildCloth(desc, mesh);
    const Real k0 = c.k0();
    nlohmann::json j;
    j["cloth"] = desc.name;
    j["k0"] = k0;
    // Boxerman's criterion (eq. 4.6) with the mean damping per unit mass of the cloth.
    const Real mean_mass = desc.material.mass / Real(c.vertexCount());
    j["boxerman_dt_max"] = num(cloth::boxermanMaxDt(k0, desc.material.damping / mean_mass));
    j["results"] = nlohmann::json::array();

    const std::vector<Real> lambdas = analysedLambdas(desc, opt);
    using cloth::IntegratorKind;
    struct Case {
        IntegratorKind kind;
        Real lambda;
        Real k = 0, g = 1, empirical = 0, predicted = 0;
        Real prediction_seconds = 0, empirical_seconds = 0;
        int radius_evaluations = 0;
        long long prediction_steps = 0;
    };
    std::vector<Case> cases;
    for (IntegratorKind kind : {IntegratorKind::ForwardEuler, IntegratorKind::SymplecticEuler,
                                IntegratorKind::Verlet, IntegratorKind::RK4})
        for (Real lambda : lambdas) cases.push_back({kind, lambda});

    const std::vector<Index> pins = pinnedVertices(desc, Index(mesh.rest.size()));
    // The filtered spectrum depends on lambda only; each is computed once, on one thread
    // like the jobs, so that it too is the same for any --jobs. Each job has a cloth of
    // its own: a ForceModel keeps scratch buffers and cannot be shared across threads.
    std::vector<Real> k_of(lambdas.size(), k0), g_of(lambdas.size(), 1);
    runJobs(opt.jobs, int(lambdas.size()), [&](int i) {
        if (lambdas[i] > 0) {
            const cloth::Cloth own = buildCloth(desc, mesh);
            const cloth::FilteredSpectrum sp =
                cloth::filteredSpectrum(own.forceModel(), own.positions(), lambdas[i]);
            k_of[i] = sp.k0, g_of[i] = sp.filter_factor;
        }
    });
    using Clock = std::chrono::steady_clock;
    const auto seconds = [](Clock::time_point a, Clock::time_point b) {
        return std::chrono::duration<double>(b - a).count();
    };
    runJobs(
        opt.jobs, int(cases.size()),
        [&](int i) {
            Case& e = cases[i];
            e.k = k_of[std::size_t(i) % lambdas.size()];
            e.g = g_of[std::size_t(i) % lambdas.size()];
            cloth::IntegratorSettings s = desc.integrator;
            s.kind = e.kind;
            s.filter = e.lambda;
            // The prediction at the cloth's rest state, where the empirical trials start;
            // timed alone (the cloth's construction is not part of it).
            const cloth::Cloth own = buildCloth(desc, mesh);
            const auto t0 = Clock::now();
            const cloth::StepMapPrediction p =
                cloth::predictMaxDt(own.forceModel(), s, own.positions(), own.velocities());
            const auto t1 = Clock::now();
            e.predicted = p.dt_max, e.radius_evaluations = p.radius_evaluations,
            e.prediction_steps = p.steps;
            cloth::EmpiricalOptions eo;
            eo.steps = opt.steps;
            e.empirical = cloth::empiricalMaxDt(mesh, desc.material, pins, s, eo);
            e.prediction_seconds = seconds(t0, t1), e.empirical_seconds = seconds(t1, Clock::now());
        },
        [&](int i) {
            if (!progress) return;
            std::ostringstream label;
            label << cloth::toString(cases[i].kind) << " lambda " << cases[i].lambda;
            progress->done(label.str());
        });
    for (const Case& e : cases)
        j["results"].push_back({{"integrator", std::string(cloth::toString(e.kind))},
                                {"lambda", e.lambda},
                                {"k0", e.k},
                                {"predicted_dt_max", num(e.predicted)},
                                {"undamped_bound", num(cloth::undampedBound(e.kind, e.k, e.g))},
                                {"empirical_dt_max", num(e.empirical)},
                                {"prediction_seconds", e.prediction_seconds},
                                {"empirical_seconds", e.empirical_seconds},
                                {"prediction_steps", e.prediction_steps},
                                {"radius_evaluations", e.radius_evaluations}});
    return j;
}

int stabilityCommand(const StabilityOptions& opt, std::ostream& out, std::ostream& err) {
    SceneDesc scene;
    try {
        scene = parseSceneFile(opt.scene);
        if (scene.cloths.empty())
            throw InputError(opt.scene + ": the scene has no cloth to analyse");
        const ClothDesc* desc = &scene.cloths.front();
        if (!opt.cloth.empty()) {
            auto it = std::find_if(scene.cloths.begin(), scene.cloths.end(),
                                   [&](const ClothDesc& c) { return c.name == opt.cloth; });
            if (it == scene.cloths.end())
                throw InputError(opt.scene + ": no cloth named \"" + opt.cloth + "\"");
            desc = &*it;
        }
        for (Real l : opt.lambdas)
            if (!(l >= 0)) throw InputError("--lambda must be >= 0, got " + std::to_string(l));
        if (opt.jobs < 1)
            throw InputError("--jobs must be >= 1 (the number of runs side by side), got " +
                             std::to_string(opt.jobs));
        const int total = int(4 * analysedLambdas(*desc, opt).size());
        nlohmann::json report;
        {
            Progress progress(err, opt.progress, "stability of cloth \"" + desc->name + "\"",
                              total);
            report = stabilityReport(scene, *desc, opt, &progress);
        }
        out << report.dump(2) << '\n';
        return kOk;
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }
}

}  // namespace tomato::app
