#pragma once
// Error against run time for the cloth integrators: every integrator, with and without
// the velocity filter, over a ladder of dt values, compared with an RK4 reference. The
// error is the RMS vertex distance to the reference at the end of the run.
//
// Reference: RK4 at dt_min / 2, dt_min / 4, ... (dt_min the smallest rung), the first
// whose own error, estimated by Richardson extrapolation from it and the run at twice
// its dt (|x_2h - x_h| / (2^4 - 1)), is below 1 % of the smallest error measured above
// round-off (or is itself at round-off).
//
// Implicit runs use CHOLMOD at a tolerance tied to the step's error: a residual tau |b|
// per step (b ~ h m a) leaves a velocity error that adds up coherently to ~tau |a| t,
// a position error ~tau |a| T^2 / 2, while an order-p method's error is ~C |a| T^2
// (dt / T)^p (omega T)^p with omega T >= 1 for any motion worth simulating. So
// tau = 0.01 (dt / T)^p keeps the solver below 1 % of the integrator's error: the curve
// shows the method, not the solver (a fixed 1e-6 gave backward Euler a floor).
//
// The same runs as tasks of a sweep folder (GNU parallel, Slurm): app/study_runner.h.
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cloth/cloth_mesh.h"
#include "cloth/cloth_settings.h"
#include "scene/scene_desc.h"

namespace tomato::app {

struct StudyOptions {
    Real duration = 0;               // simulated seconds; 0 = the scene's duration
    int ladder_low = -4;             // dt = anchor * 2^k for k in [low, high], anchor = predicted
    int ladder_high = 2;             //   largest stable dt of symplectic Euler
    int max_reference_halvings = 6;  // reference dt >= smallest ladder dt / 2^this
    Real lambda = 1;                 // filter strength of the filtered runs
    int jobs = 1;  // runs side by side, each on one thread (same numbers for any N)
};

struct StudyRun {
    cloth::IntegratorSettings settings;
    Real dt = 0;
    Real error = 0;
    double seconds = 0;
    bool stable = true;
    Real tolerance = 0;   // linear-solver tolerance (implicit runs)
    Vec3Array positions;  // final positions (reference; cleared for ladder runs)
};

// One method's curve: error against dt over its stable runs.
struct StudyCurve {
    cloth::IntegratorKind kind{};
    Real lambda = 0;
    int expected_order = 0;
    Real slope = 0;         // least-squares slope of log error against log dt (NaN: < 2 points)
    int fitted_points = 0;  // stable runs with the error above round-off
    bool monotone = true;   // the error falls with dt over those runs
    std::string reason;     // why not monotone or not at its order; empty when it is
};

struct StudyResult {
    std::string cloth;
    Real duration = 0;
    Real dt_anchor = 0;
    StudyRun reference;
    Real reference_error = 0;  // Richardson estimate of the reference's own error
    Real round_off = 0;        // errors below this are round-off (excluded from fits)
    std::vector<StudyRun> runs;
    std::vector<StudyCurve> curves;
};

int expectedOrder(cloth::IntegratorKind kind);

class Progress;

// Simulates one cloth alone (its mesh from buildClothMesh) for `duration` with the given
// settings.
StudyRun simulateCloth(const SceneDesc& scene, const ClothDesc& desc, const cloth::ClothMesh& mesh,
                       const cloth::IntegratorSettings& settings, Real duration);
// The ladder of a study: every run's settings, in the order of StudyResult::runs (each
// integrator, unfiltered then filtered, over the dts of the ladder).
struct StudyPlan {
    Real duration = 0;
    Real dt_anchor = 0;
    std::vector<cloth::IntegratorSettings> settings;
};
StudyPlan planStudy(const SceneDesc& scene, const ClothDesc& desc, const StudyOptions& options);

// A run of `dt` over `duration` takes studySteps equal steps of studyStep (the dt its
// StudyRun reports).
long long studySteps(Real duration, Real dt);
Real studyStep(Real duration, Real dt);

// The reference runs, the errors and the curves, from the ladder's runs (plan order,
// final positions kept). reference(halving, settings) runs RK4 with `settings` (its dt
// the reference's) for the halving-th candidate of study.h's reference search.
using ReferenceRun = std::function<StudyRun(int halving, const cloth::IntegratorSettings&)>;
StudyResult finishStudy(const StudyPlan& plan, const std::string& cloth, std::vector<StudyRun> runs,
                        const ReferenceRun& reference, const StudyOptions& options);

// The reference and the ladder, in this process; `progress`, when given, advances once
// per run.
StudyResult studyCloth(const SceneDesc& scene, const ClothDesc& desc, const StudyOptions& options,
                       Progress* progress = nullptr);
nlohmann::json toJson(const StudyResult& result);

struct StudyCommandOptions {
    std::string scene;
    std::string cloth;      // empty: the first cloth
    std::string plot;       // PNG path; empty: no plot
    bool progress = false;  // a live progress line on `err` (only on a terminal)
    StudyOptions study;
};
int studyScene(const StudyCommandOptions& options, std::ostream& out, std::ostream& err);

// The cloth options.cloth names (the first without a name), or nullptr after saying on
// `err` why there is none.
const ClothDesc* studiedCloth(const SceneDesc& scene, const StudyCommandOptions& options,
                              std::ostream& err);

// Draws the study's JSON as a log-log PNG at `plot` (scripts/plot_study.py, matplotlib).
int plotStudy(const nlohmann::json& study, const std::string& plot, std::ostream& err);

}  // namespace tomato::app
