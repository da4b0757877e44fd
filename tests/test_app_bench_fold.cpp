// The "fold" rows of `tomato bench contact` (bench/harness/bench_fold.h): the report's
// shape, contacts resolved once the sides touch and no intersection in the timed frames.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "harness/bench_fold.h"

TEST(BenchFold, QuickRowHasBothStagesContactsAndNoIntersection) {
    tomato::bench::BenchFoldOptions o;
    o.quick = true;
    const nlohmann::json j = tomato::bench::benchFold(o);
    ASSERT_EQ(j.size(), 1u);
    const auto& r = j[0];
    for (const char* k :
         {"grid", "vertices", "dt", "steps", "warmup_steps", "us_per_step", "contacts_per_step",
          "us_per_contact", "fail_safe_share", "self_contact_over_cloth", "intersections"})
        EXPECT_TRUE(r.contains(k)) << k;
    for (const char* s : {"cloth", "self_contact"})
        EXPECT_GT(r["us_per_step"][s].get<double>(), 0.0) << s;
    EXPECT_EQ(r["vertices"], 256);
    EXPECT_GT(r["contacts_per_step"].get<double>(), 0.0);
    EXPECT_GE(r["fail_safe_share"].get<double>(), 0.0);
    EXPECT_LE(r["fail_safe_share"].get<double>(), 1.0);
    EXPECT_EQ(r["intersections"], 0);
}
