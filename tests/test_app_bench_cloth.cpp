// `tomato bench cloth --json` in quick mode: the JSON contract and the behaviours the
// benchmark is there to show (the filter's gain, Algorithm 2's prediction, stability).
#include <gtest/gtest.h>

#include "harness/bench_cloth.h"

using tomato::bench::benchCloth;
using tomato::bench::BenchClothOptions;

TEST(BenchCloth, QuickModeHasEveryTableWithSaneValues) {
    BenchClothOptions o;
    o.quick = true;
    const nlohmann::json j = benchCloth(o);
    ASSERT_TRUE(j.contains("step_time"));
    ASSERT_TRUE(j.contains("filter"));
    ASSERT_TRUE(j.contains("dt_max_vs_lambda"));
    ASSERT_TRUE(j.contains("time_vs_k0"));
    bool saw_stiff = false, saw_cholmod = false;
    for (const auto& r : j["step_time"]) {
        for (const char* key :
             {"integrator", "solver", "n", "vertices", "ms_per_step", "iterations"})
            ASSERT_TRUE(r.contains(key)) << key;
        EXPECT_EQ(r["vertices"].get<int>(), r["n"].get<int>() * r["n"].get<int>());
        EXPECT_GT(r["ms_per_step"].get<double>(), 0);
        EXPECT_TRUE(r["stable"].get<bool>()) << r.dump();
        saw_stiff |= r["case"] == "stiff";
        saw_cholmod |= r["solver"] == "cholmod";
    }
    EXPECT_TRUE(saw_stiff);
    EXPECT_TRUE(saw_cholmod);
    const auto& f = j["filter"];
    EXPECT_EQ(f["lambda"].get<double>(), 1.0);
    EXPECT_GE(f["gain"].get<double>(), 1.25);  // sec. 4.4.4.1: at least 25 % more dt
    EXPECT_NEAR(f["gain"].get<double>(),
                f["dt_max_filtered"].get<double>() / f["dt_max_unfiltered"].get<double>(), 1e-12);
    EXPECT_GT(f["cost_fraction"].get<double>(), 0);
    for (const auto& r : j["dt_max_vs_lambda"]) {
        const double p = r["predicted"], e = r["empirical"];
        EXPECT_NEAR(p, e, 0.1 * e) << r.dump();  // Algorithm 2 predicts the limit
    }
    // Fig. 4.13: every method is stable at its own dt; the explicit dt shrinks with k0.
    double dt_low = 0, dt_high = 0;
    for (const auto& r : j["time_vs_k0"]) {
        EXPECT_TRUE(r["stable"].get<bool>()) << r.dump();
        EXPECT_GT(r["seconds_per_simulated_second"].get<double>(), 0);
        if (r["integrator"] == "symplectic_euler")
            (r["k0"].get<double>() < 1e4 ? dt_low : dt_high) = r["dt"];
    }
    EXPECT_GT(dt_low, 4 * dt_high);  // k0 1e3 -> 1e6: dt ~ 1/sqrt(k0) (0.0018 s), capped at 0.01
}
