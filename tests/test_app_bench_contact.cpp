// `tomato bench contact --json --quick`: the report's shape (bench/harness/bench_contact.h),
// and the CCD's zero false negatives on the queries built to hit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "harness/bench_contact.h"

TEST(BenchContact, QuickReportHasBothSetsAndNoFalseNegatives) {
    tomato::bench::BenchContactOptions o;
    o.quick = true;
    const nlohmann::json j = tomato::bench::benchContact(o);
    EXPECT_EQ(j.at("threads"), 1);
    ASSERT_EQ(j.at("ccd").size(), 2u);
    EXPECT_EQ(j["ccd"][0]["set"], "random");
    EXPECT_EQ(j["ccd"][1]["set"], "near_contact");
    for (const auto& r : j["ccd"]) {
        for (const char* k : {"set", "queries", "ns_per_query", "hits", "must_hit",
                              "false_negatives", "baseline", "ratio_to_baseline"})
            EXPECT_TRUE(r.contains(k)) << k;
        EXPECT_GT(r["ns_per_query"].get<double>(), 0.0);
        EXPECT_EQ(r["false_negatives"], 0);
        EXPECT_GE(r["hits"].get<long>(), r["must_hit"].get<long>());
        EXPECT_TRUE(r["baseline"].contains("false_negatives"));
    }
    // Half of the near-contact set is built to cross the triangle's interior.
    EXPECT_EQ(j["ccd"][1]["must_hit"], 10000);
}
