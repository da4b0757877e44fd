// `tomato bench contact --json --quick`: the report's shape (bench/harness/bench_contact.h),
// the CCD's zero false negatives on the queries built to hit, and the cloth rows
// (bench/harness/bench_cloth_contact.h).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "harness/bench_cloth_contact.h"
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

TEST(BenchContact, QuickClothRowsTimeTheClothContactStageAgainstTheClothStep) {
    tomato::bench::BenchClothContactOptions o;
    o.quick = true;
    const nlohmann::json j = tomato::bench::benchClothContact(o);
    ASSERT_EQ(j.size(), 1u);
    const nlohmann::json& r = j[0];
    for (const char* k : {"scene", "grid", "cloth_vertices", "dt", "steps", "us_per_step",
                          "contacts_per_step", "us_per_contact", "contact_over_cloth"})
        EXPECT_TRUE(r.contains(k)) << k;
    EXPECT_EQ(r["cloth_vertices"], 16 * 16);
    // The cloth starts on the table top: the part over it is in contact at once.
    EXPECT_GT(r["contacts_per_step"].get<double>(), 0.0);
    EXPECT_GT(r["us_per_step"]["cloth"].get<double>(), 0.0);
    EXPECT_GT(r["us_per_step"]["cloth_contact"].get<double>(), 0.0);
}
