// The "pour" rows of `tomato bench contact` (bench/harness/bench_pour.h): the report's
// shape and zero leaks at dt and at 4 dt (the cloth's boundary samples hold the liquid,
// so contacts_per_step may be 0).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "harness/bench_pour.h"

TEST(BenchPour, QuickRowHasEveryStageContactsAndNoLeaks) {
    tomato::bench::BenchPourOptions o;
    o.quick = true;
    const nlohmann::json j = tomato::bench::benchPour(o);
    ASSERT_EQ(j.size(), 1u);
    const auto& r = j[0];
    for (const char* k :
         {"particles", "cloth_vertices", "dt", "steps", "us_per_step", "contacts_per_step",
          "us_per_contact", "contact_over_fluid", "leaks_dt", "leaks_4dt"})
        EXPECT_TRUE(r.contains(k)) << k;
    for (const char* s : {"cloth", "neighbours", "fluid", "broad_phase", "contact"})
        EXPECT_GT(r["us_per_step"][s].get<double>(), 0.0) << s;
    EXPECT_GT(r["particles"].get<long>(), 1000);
    EXPECT_GE(r["contacts_per_step"].get<double>(), 0.0);
    EXPECT_FALSE(r.contains("unstable_4dt"));
    EXPECT_EQ(r["leaks_dt"], 0);
    EXPECT_EQ(r["leaks_4dt"], 0);
}
