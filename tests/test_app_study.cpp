// `tomato study`: error against run time. The error must fall as dt falls for a
// convergent method, the reference must be the most expensive stable run, and explicit
// runs past the stability limit must be marked unstable with no error.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/progress.h"
#include "app/study.h"
#include "scene/scene_parser.h"

using namespace tomato;

namespace {
SceneDesc smallSheet() {
    return parseSceneFile(std::string(TOMATO_SOURCE_DIR) + "/tests/data/scenes/small_sheet.tomato");
}
}  // namespace

TEST(Study, ErrorFallsWithDtAndExplicitRunsPastTheLimitAreUnstable) {
    const SceneDesc scene = smallSheet();
    app::StudyOptions opt;
    opt.ladder_low = -3;
    opt.ladder_high = 3;
    const app::StudyResult r = app::studyCloth(scene, scene.cloths[0], opt);
    ASSERT_GT(r.dt_anchor, 0);
    EXPECT_LT(r.reference.dt, r.dt_anchor * std::ldexp(1.0, opt.ladder_low));

    std::map<std::pair<std::string, Real>, std::vector<const app::StudyRun*>> curves;
    for (const auto& run : r.runs)
        curves[{std::string(cloth::toString(run.settings.kind)), run.settings.filter}].push_back(
            &run);
    // 4 explicit integrators x 2 lambdas + 2 implicit x 1, 7 dts each.
    EXPECT_EQ(curves.size(), 10u);
    for (const auto& [key, runs] : curves) {
        ASSERT_EQ(runs.size(), 7u) << key.first;
        // The smallest dt is stable for every method. Unfiltered methods converge: the
        // error at the smallest dt is below the error at the largest stable dt. The
        // filter is not consistent (it smooths velocities once per step, so more steps
        // smooth more), hence no convergence claim for the filtered runs.
        ASSERT_TRUE(runs.front()->stable) << key.first << " lambda " << key.second;
        const app::StudyRun* coarsest = nullptr;
        for (const auto* run : runs)
            if (run->stable) coarsest = run;
        if (key.second == 0 && coarsest != runs.front()) {
            EXPECT_LT(runs.front()->error, coarsest->error) << key.first;
        }
    }
    // 8x the explicit limit: unfiltered symplectic Euler must blow up.
    const auto& se = curves[{"symplectic_euler", 0.0}];
    EXPECT_FALSE(se.back()->stable);
    // Backward Euler is stable on the whole ladder.
    for (const auto* run : curves[{"backward_euler", 0.0}]) EXPECT_TRUE(run->stable);

    const auto j = app::toJson(r);
    EXPECT_TRUE(j.contains("reference"));
    ASSERT_EQ(j["runs"].size(), r.runs.size());
    for (const auto& run : j["runs"]) {
        for (const char* k : {"integrator", "lambda", "dt", "error", "seconds", "stable"})
            EXPECT_TRUE(run.contains(k)) << k;
        if (!run["stable"].get<bool>()) {
            EXPECT_TRUE(run["error"].is_null());
        }
    }
}

namespace {
// `tomato study` in process on the small sheet, cut down so that it stays cheap: a
// three-rung ladder over 0.05 s.
nlohmann::json studyJson(int jobs, std::string& err_text) {
    app::StudyCommandOptions o;
    o.scene = std::string(TOMATO_SOURCE_DIR) + "/tests/data/scenes/small_sheet.tomato";
    o.study.duration = 0.05;
    o.study.ladder_low = -2;
    o.study.ladder_high = 0;
    o.study.jobs = jobs;
    o.progress = false;  // what the command line sets when stderr is not a terminal
    std::ostringstream out, err;
    EXPECT_EQ(app::studyScene(o, out, err), 0) << err.str();
    err_text = err.str();
    return nlohmann::json::parse(out.str());
}
}  // namespace

TEST(Study, JobsDoNotChangeTheNumbersAndNoProgressOffATerminal) {
    std::string err1, err2;
    const auto a = studyJson(1, err1), b = studyJson(2, err2);
    EXPECT_EQ(err1, "");
    EXPECT_EQ(err2, "");
    EXPECT_EQ(a["dt_anchor"], b["dt_anchor"]);
    EXPECT_EQ(a["reference"]["dt"], b["reference"]["dt"]);
    ASSERT_EQ(a["runs"].size(), 30u);  // 10 curves x 3 dts
    ASSERT_EQ(a["runs"].size(), b["runs"].size());
    for (std::size_t i = 0; i < a["runs"].size(); ++i) {
        const auto &x = a["runs"][i], &y = b["runs"][i];
        for (const char* k : {"integrator", "lambda", "dt", "error", "stable"})
            EXPECT_EQ(x[k], y[k]) << i << " " << k;
    }
}

TEST(Progress, SilentWhenDisabledAndCountsWhenEnabled) {
    std::ostringstream off, on;
    {
        app::Progress p(off, false, "study", 2);
        p.advance("a");
        p.advance("b");
        p.finish();
    }
    EXPECT_EQ(off.str(), "");
    {
        app::Progress p(on, true, "study", 2);
        p.done("first run");
        EXPECT_NE(on.str().find("1/2"), std::string::npos) << on.str();
        EXPECT_NE(on.str().find("first run"), std::string::npos) << on.str();
        EXPECT_NE(on.str().find("left"), std::string::npos) << on.str();
        p.done("second run");
    }  // the destructor ends the line
    EXPECT_NE(on.str().find("2/2"), std::string::npos) << on.str();
    EXPECT_EQ(on.str().back(), '\n');
}

// The work-precision study on the sample stiff sheet (point damping): every unfiltered
// curve is monotone and its fitted slope is the method's order within 0.2, so the plot
// shows the integrators, not the reference or the linear solver's floor.
TEST(Study, StiffSheetSlopesAreTheMethodsOrders) {
    const SceneDesc scene =
        parseSceneFile(std::string(TOMATO_SOURCE_DIR) + "/scenes/stiff_sheet.tomato");
    app::StudyOptions opt;
    opt.duration = 0.05;
    opt.jobs = 2;
    const app::StudyResult r = app::studyCloth(scene, scene.cloths[0], opt);
    int checked = 0;
    for (const app::StudyCurve& c : r.curves) {
        if (c.lambda != 0) continue;
        const std::string name(cloth::toString(c.kind));
        EXPECT_TRUE(c.monotone) << name << ": " << c.reason;
        ASSERT_GE(c.fitted_points, 2) << name;
        EXPECT_NEAR(c.slope, c.expected_order, 0.2) << name << ": " << c.reason;
        ++checked;
    }
    EXPECT_EQ(checked, 6);  // forward, symplectic, Verlet, RK4, backward Euler, BDF2
}

// The same on the default handkerchief (projected damping, compressed springs while it
// swings): BDF2 stays second order only because its linearised solve takes the exact
// position Jacobian on the right-hand side; forward Euler's runs near its limit, where
// its error grows exponentially with dt, are left out of the fit rather than steepening it.
TEST(Study, HandkerchiefSlopesAreTheMethodsOrders) {
    const SceneDesc scene =
        parseSceneFile(std::string(TOMATO_SOURCE_DIR) + "/scenes/handkerchief.tomato");
    app::StudyOptions opt;
    opt.duration = 0.03;
    opt.jobs = 2;
    const app::StudyResult r = app::studyCloth(scene, scene.cloths[0], opt);
    int checked = 0;
    for (const app::StudyCurve& c : r.curves) {
        const std::string name =
            std::string(cloth::toString(c.kind)) + (c.lambda != 0 ? " filtered" : "");
        EXPECT_TRUE(c.monotone) << name << ": " << c.reason;
        if (c.lambda != 0) continue;
        ASSERT_GE(c.fitted_points, 2) << name;
        EXPECT_NEAR(c.slope, c.expected_order, 0.2) << name << ": " << c.reason;
        ++checked;
    }
    EXPECT_EQ(checked, 6);
}
