// `tomato stability`: the report's contract, and the prediction of eq. 4.18 within 10 %
// of the bisection for symplectic Euler without the filter.
#include <gtest/gtest.h>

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
