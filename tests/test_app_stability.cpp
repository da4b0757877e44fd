// `tomato stability`: the report's contract, and the prediction of eq. 4.18 within 10 %
// of the bisection for symplectic Euler without the filter.
#include <gtest/gtest.h>

#include <sstream>

#include "app/stability_report.h"
#include "scene/scene_parser.h"

using namespace tomato;

TEST(Stability, ReportMatchesContractAndPredictionHolds) {
    const SceneDesc scene =
        parseSceneFile(std::string(TOMATO_SOURCE_DIR) + "/tests/data/scenes/small_sheet.tomato");
    app::StabilityOptions opt;
    opt.lambdas = {0, 1};
    const auto j = app::stabilityReport(scene, scene.cloths[0], opt);
    EXPECT_EQ(j["cloth"], "sheet");
    ASSERT_TRUE(j["k0"].is_number());
    EXPECT_GT(j["k0"].get<double>(), 0);
    ASSERT_EQ(j["results"].size(), 8u);  // 4 explicit integrators x 2 lambdas
    bool checked = false;
    for (const auto& r : j["results"]) {
        for (const char* k : {"integrator", "lambda", "predicted_dt_max", "empirical_dt_max"})
            ASSERT_TRUE(r.contains(k)) << k;
        if (r["integrator"] == "symplectic_euler" && r["lambda"].get<double>() == 0) {
            const double p = r["predicted_dt_max"], e = r["empirical_dt_max"];
            EXPECT_NEAR(p / e, 1.0, 0.10) << "predicted " << p << " empirical " << e;
            checked = true;
        }
    }
    EXPECT_TRUE(checked);
}

namespace {
nlohmann::json stabilityJson(int jobs, std::string& err_text) {
    app::StabilityOptions o;
    o.scene = std::string(TOMATO_SOURCE_DIR) + "/tests/data/scenes/small_sheet.tomato";
    o.lambdas = {0, 1};
    o.steps = 100;
    o.jobs = jobs;
    o.progress = false;  // what the command line sets when stderr is not a terminal
    std::ostringstream out, err;
    EXPECT_EQ(app::stabilityCommand(o, out, err), 0) << err.str();
    err_text = err.str();
    return nlohmann::json::parse(out.str());
}
}  // namespace

TEST(Stability, JobsDoNotChangeTheNumbersAndNoProgressOffATerminal) {
    std::string err1, err2;
    const auto a = stabilityJson(1, err1), b = stabilityJson(2, err2);
    EXPECT_EQ(err1, "");
    EXPECT_EQ(err2, "");
    // Everything but the measured seconds must match.
    auto strip = [](nlohmann::json j) {
        for (auto& r : j["results"]) r.erase("prediction_seconds"), r.erase("empirical_seconds");
        return j;
    };
    EXPECT_EQ(strip(a), strip(b));
}
