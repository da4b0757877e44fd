// `tomato study SCENE --json [--plot FILE]`: error against run time for every cloth
// integrator, with and without the velocity filter (thesis figs. 4.12, 4.13 ask the same
// question: which method gives a given accuracy fastest). See study.h for the reference
// and the solver tolerance.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "app/child_process.h"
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

// The number of ladder runs, for the progress line: per dt 4 explicit integrators with
// and without the filter and 2 implicit (the reference runs come after, one at a time).
int studyRunCount(const StudyOptions& opt) { return 10 * (opt.ladder_high - opt.ladder_low + 1); }

// Richardson's divisor 2^p - 1 for RK4.
constexpr Real kRichardsonRk4 = 15;
// Errors below kRoundOff times the cloth's size are round-off: ~1e3 ulps of a coordinate
// after thousands of steps.
constexpr Real kRoundOff = 1e-12;

Real extent(const Vec3Array& x) {
    Real e = 0;
    for (const Vec3& p : x) e = std::max(e, p.cwiseAbs().maxCoeff());
    return std::max<Real>(e, 1e-3);
}

void describeCurve(StudyCurve& c, const std::vector<const StudyRun*>& runs, Real round_off) {
    // runs: this curve's runs, smallest dt first.
    std::vector<const StudyRun*> fit;
    int unstable = 0, below = 0;
    Real unstable_from = 0;
    for (const StudyRun* r : runs) {
        if (!r->stable) {
            if (unstable++ == 0) unstable_from = r->dt;
            continue;
        }
        if (!(r->error > round_off)) {
            ++below;
            continue;
        }
        fit.push_back(r);
    }
    // A run past the method's stability limit can still finish within the study's
    // duration, with an error that jumps by far more than the order predicts (Verlet on
    // the stiff sheet: x15000 over one doubling, where 4 is second order; forward Euler on
    // the handkerchief: x7.9 where 2 is first order, its growth exp(c w^2 h t) taking
    // over). Such runs are not in the asymptotic range: the fit stops before the first
    // of them, and the reason says so, since they would otherwise steepen the slope. Four
    // times the order's ratio is two more bits lost in one doubling than the order
    // explains (the asymptotic doublings of the sample scenes stay within 1.1 times it).
    int diverging = 0;
    Real diverging_from = 0;
    for (std::size_t i = 1; i < fit.size(); ++i) {
        const Real ratio = fit[i]->error / fit[i - 1]->error;
        const Real expected = std::pow(fit[i]->dt / fit[i - 1]->dt, Real(c.expected_order));
        if (ratio > 4 * expected) {
            diverging = int(fit.size() - i);
            diverging_from = fit[i]->dt;
            fit.resize(i);
            break;
        }
    }
    c.fitted_points = int(fit.size());
    c.slope = std::numeric_limits<Real>::quiet_NaN();
    if (fit.size() >= 2) {
        Real sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (const StudyRun* r : fit) {
            const Real x = std::log(r->dt), y = std::log(r->error);
            sx += x, sy += y, sxx += x * x, sxy += x * y;
        }
        const Real n = Real(fit.size());
        c.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    }
    for (std::size_t i = 1; i < fit.size(); ++i)
        if (!(fit[i]->error > fit[i - 1]->error)) c.monotone = false;
    std::ostringstream why;
    if (unstable) why << unstable << " run(s) unstable from dt " << unstable_from << "; ";
    if (below) why << below << " run(s) at round-off; ";
    if (diverging)
        why << diverging << " run(s) from dt " << diverging_from
            << " left out of the fit: their error grows far faster than the order (past the "
               "stability limit); ";
    if (!c.monotone) {
        why << "error not falling with dt: "
            << (cloth::isImplicit(c.kind) ? "linear-solver floor"
                                          : "the runs near the stability limit")
            << "; ";
    } else if (fit.size() < 2) {
        why << "fewer than 2 runs above round-off: no slope; ";
    } else if (std::abs(c.slope - c.expected_order) > 0.2) {
        why << "slope " << c.slope << " is not the order " << c.expected_order;
        if (c.lambda > 0) why << " (the filter acts at the larger dts)";
        why << "; ";
    }
    c.reason = why.str();
    if (c.reason.size() >= 2) c.reason.resize(c.reason.size() - 2);
}

}  // namespace

int expectedOrder(cloth::IntegratorKind kind) {
    using cloth::IntegratorKind;
    switch (kind) {
        case IntegratorKind::Verlet:
        case IntegratorKind::BDF2:
            return 2;
        case IntegratorKind::RK4:
            return 4;
        default:
            return 1;
    }
}

long long studySteps(Real duration, Real dt) {
    return std::max<long long>(1, std::llround(duration / dt));
}

Real studyStep(Real duration, Real dt) { return duration / Real(studySteps(duration, dt)); }

StudyRun simulateCloth(const SceneDesc& scene, const ClothDesc& desc, const cloth::ClothMesh& mesh,
                       const cloth::IntegratorSettings& settings, Real duration) {
    ClothDesc d = desc;
    d.integrator = settings;
    cloth::Cloth c = buildCloth(d, mesh);
    StudyRun run;
    run.settings = settings;
    const long long n = studySteps(duration, settings.dt);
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

StudyPlan planStudy(const SceneDesc& scene, const ClothDesc& desc, const StudyOptions& opt) {
    StudyPlan plan;
    plan.duration = opt.duration > 0 ? opt.duration : scene.duration;
    const cloth::ClothMesh mesh = buildClothMesh(scene, desc);

    // The ladder is anchored at the predicted explicit limit, so it spans stable and
    // unstable explicit runs and shows where implicit methods take over.
    cloth::IntegratorSettings probe = desc.integrator;
    probe.kind = cloth::IntegratorKind::SymplecticEuler;
    probe.filter = 0;
    ClothDesc pd = desc;
    pd.integrator = probe;
    const Real dt0 = buildCloth(pd, mesh).predictedMaxDt();
    plan.dt_anchor = dt0;
    std::vector<Real> ladder;
    for (int k = opt.ladder_low; k <= opt.ladder_high; ++k)
        ladder.push_back(dt0 * std::ldexp(1.0, k));

    using cloth::IntegratorKind;
    const IntegratorKind kinds[] = {IntegratorKind::ForwardEuler,  IntegratorKind::SymplecticEuler,
                                    IntegratorKind::Verlet,        IntegratorKind::RK4,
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
                s.filter_form = cloth::FilterForm::Consistent;
                s.dt = dt;
                if (cloth::isImplicit(kind)) {
                    // study.h: tau = 0.01 (dt / T)^p, CHOLMOD (a direct solve below its
                    // reuse tolerance; CG would need thousands of iterations at 1e-12).
                    s.solver = cloth::LinearSolverKind::Cholmod;
                    s.cg_tolerance = std::max<Real>(
                        1e-15, 0.01 * std::pow(dt / plan.duration, Real(expectedOrder(kind))));
                }
                plan.settings.push_back(s);
            }
    }
    return plan;
}

StudyResult studyCloth(const SceneDesc& scene, const ClothDesc& desc, const StudyOptions& opt,
                       Progress* progress) {
    const StudyPlan plan = planStudy(scene, desc, opt);
    const cloth::ClothMesh mesh = buildClothMesh(scene, desc);
    const std::vector<cloth::IntegratorSettings>& settings = plan.settings;
    std::vector<StudyRun> runs(settings.size());
    runJobs(
        opt.jobs, int(settings.size()),
        [&](int i) {
            runs[i] = simulateCloth(scene, desc, mesh, settings[i], plan.duration);
            runs[i].tolerance = cloth::isImplicit(settings[i].kind) ? settings[i].cg_tolerance : 0;
        },
        [&](int i) {
            if (!progress) return;
            const auto& s = settings[i];
            std::ostringstream label;
            label.precision(3);
            label << cloth::toString(s.kind);
            if (s.filter > 0) label << " lambda " << s.filter;
            label << " dt " << s.dt;
            progress->done(label.str());
        });
    return finishStudy(
        plan, desc.name, std::move(runs),
        [&](int, const cloth::IntegratorSettings& ref) {
            return simulateCloth(scene, desc, mesh, ref, plan.duration);
        },
        opt);
}

StudyResult finishStudy(const StudyPlan& plan, const std::string& cloth_name,
                        std::vector<StudyRun> runs, const ReferenceRun& reference,
                        const StudyOptions& opt) {
    using cloth::IntegratorKind;
    StudyResult result;
    result.cloth = cloth_name;
    result.duration = plan.duration;
    result.dt_anchor = plan.dt_anchor;
    // The reference (study.h): RK4 halvings below the ladder's smallest dt until its
    // Richardson error is below 1 % of the smallest error above round-off.
    const StudyRun* rk4_coarse = nullptr;
    for (const StudyRun& r : runs)
        if (r.settings.kind == IntegratorKind::RK4 && r.settings.filter == 0 &&
            r.dt == runs.front().dt)
            rk4_coarse = &r;
    for (const StudyRun& r : runs)
        if (r.settings.kind == IntegratorKind::RK4 && r.settings.filter == 0 &&
            (!rk4_coarse || r.dt < rk4_coarse->dt))
            rk4_coarse = &r;
    if (!rk4_coarse || !rk4_coarse->stable)
        throw InstabilityError("RK4 at the smallest dt of the ladder went unstable on cloth \"" +
                               cloth_name + "\"; the scene is too stiff to study");
    StudyRun coarse = *rk4_coarse;
    cloth::IntegratorSettings ref = coarse.settings;
    for (int halving = 1;; ++halving) {
        ref.dt = coarse.dt / 2;
        StudyRun fine = reference(halving, ref);
        if (!fine.stable)
            throw InstabilityError("the RK4 reference run of cloth \"" + cloth_name +
                                   "\" went unstable at dt = " + std::to_string(ref.dt) + " s");
        result.round_off = kRoundOff * extent(fine.positions);
        result.reference_error = rmsDistance(coarse.positions, fine.positions) / kRichardsonRk4;
        Real smallest = std::numeric_limits<Real>::infinity();
        for (const StudyRun& r : runs) {
            if (!r.stable) continue;
            const Real e = rmsDistance(r.positions, fine.positions);
            if (e > result.round_off) smallest = std::min(smallest, e);
        }
        result.reference = std::move(fine);
        if (result.reference_error <= result.round_off ||
            result.reference_error <= 0.01 * smallest || halving >= opt.max_reference_halvings)
            break;
        coarse = result.reference;
    }

    for (StudyRun& run : runs) {
        if (run.stable) run.error = rmsDistance(run.positions, result.reference.positions);
        run.positions.clear();
    }
    result.runs = std::move(runs);
    std::map<std::pair<int, Real>, std::vector<const StudyRun*>> by_curve;
    for (const StudyRun& r : result.runs)
        by_curve[{int(r.settings.kind), r.settings.filter}].push_back(&r);
    for (auto& [key, curve_runs] : by_curve) {
        std::sort(curve_runs.begin(), curve_runs.end(),
                  [](auto* a, auto* b) { return a->dt < b->dt; });
        StudyCurve c;
        c.kind = IntegratorKind(key.first);
        c.lambda = key.second;
        c.expected_order = expectedOrder(c.kind);
        describeCurve(c, curve_runs, result.round_off);
        result.curves.push_back(c);
    }
    return result;
}

nlohmann::json toJson(const StudyResult& r) {
    auto num = [](Real v) {
        return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    nlohmann::json j;
    j["cloth"] = r.cloth;
    j["duration"] = r.duration;
    j["dt_anchor"] = num(r.dt_anchor);
    j["reference"] = {{"integrator", std::string(cloth::toString(r.reference.settings.kind))},
                      {"lambda", r.reference.settings.filter},
                      {"dt", r.reference.dt},
                      {"seconds", r.reference.seconds},
                      {"richardson_error", num(r.reference_error)}};
    j["round_off"] = num(r.round_off);
    j["curves"] = nlohmann::json::array();
    for (const StudyCurve& c : r.curves)
        j["curves"].push_back({{"integrator", std::string(cloth::toString(c.kind))},
                               {"lambda", c.lambda},
                               {"expected_order", c.expected_order},
                               {"slope", num(c.slope)},
                               {"fitted_points", c.fitted_points},
                               {"monotone", c.monotone},
                               {"reason", c.reason}});
    j["runs"] = nlohmann::json::array();
    for (const StudyRun& run : r.runs)
        j["runs"].push_back({{"integrator", std::string(cloth::toString(run.settings.kind))},
                             {"lambda", run.settings.filter},
                             {"dt", run.dt},
                             {"error", run.stable ? num(run.error) : nlohmann::json(nullptr)},
                             {"seconds", run.seconds},
                             {"stable", run.stable},
                             {"tolerance", run.tolerance}});
    return j;
}

const ClothDesc* studiedCloth(const SceneDesc& scene, const StudyCommandOptions& opt,
                              std::ostream& err) {
    if (scene.cloths.empty()) {
        err << opt.scene
            << ": error: `study` compares cloth integrators, but the scene has no cloth\n";
        return nullptr;
    }
    const ClothDesc* desc = &scene.cloths.front();
    if (!opt.cloth.empty()) {
        desc = nullptr;
        for (const auto& c : scene.cloths)
            if (c.name == opt.cloth) desc = &c;
        if (!desc) {
            err << opt.scene << ": error: no cloth named \"" << opt.cloth << "\" in the scene\n";
            return nullptr;
        }
    }
    return desc;
}

int studyScene(const StudyCommandOptions& opt, std::ostream& out, std::ostream& err) {
    SceneDesc scene;
    try {
        scene = parseSceneFile(opt.scene);
    } catch (const InputError& e) {
        err << e.what() << '\n';
        return kBadInput;
    }
    const ClothDesc* desc = studiedCloth(scene, opt, err);
    if (!desc) return kBadInput;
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
    return opt.plot.empty() ? kOk : plotStudy(j, opt.plot, err);
}

int plotStudy(const nlohmann::json& j, const std::string& plot, std::ostream& err) {
    // The plot is drawn by matplotlib (python3-matplotlib) from the JSON.
    const std::string json_path = plot + ".json";
    io::writeFileAtomically(json_path, [&](std::ostream& o) { o << j.dump(); });
    const std::string script = std::string(TOMATO_SCRIPT_DIR) + "/plot_study.py";
    // Debian's interpreter first: matplotlib comes from python3-matplotlib, which a
    // python3 earlier on PATH (pyenv, a venv) may not see.
    const std::string python =
        std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    const int rc = runProgram({python, script, json_path, plot});
    std::filesystem::remove(json_path);
    if (rc != 0) {
        err << "error: plotting failed (" << python << " " << script << " " << json_path << " "
            << plot << ", status " << rc << "); is python3-matplotlib installed?\n";
        return kFailure;
    }
    return kOk;
}

}  // namespace tomato::app
