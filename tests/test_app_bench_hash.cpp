// `tomato bench hash --json` in quick mode: the JSON contract of bench_hash.h and
// sane values (every structure finds the same neighbour count).
#include <gtest/gtest.h>

#include "core/error.h"
#include "harness/bench_hash.h"

TEST(AppBenchHash, QuickModeHasTheContractedFields) {
    tomato::bench::BenchHashOptions o;
    o.quick = true;
    const nlohmann::json j = tomato::bench::benchHash(o);
    EXPECT_EQ(j.at("threads").get<int>(), 1);  // the default: one thread, as the thesis
    ASSERT_EQ(j.at("scenes").size(), 2u);
    for (const auto& s : j.at("scenes")) {
        EXPECT_TRUE(s.contains("name"));
        ASSERT_EQ(s.at("uniform").size(), 7u);  // cells 2^-3 .. 2^3
        EXPECT_DOUBLE_EQ(s.at("uniform")[0].at("cell").get<double>(), 0.125);
        for (const auto& u : s.at("uniform")) {
            EXPECT_GT(u.at("seconds").get<double>(), 0);
            EXPECT_GT(u.at("sph_seconds").get<double>(), 0);
        }
        EXPECT_GT(s.at("hierarchical").at("seconds").get<double>(), 0);
        EXPECT_GT(s.at("hierarchical").at("sph_seconds").get<double>(), 0);
    }
    ASSERT_EQ(j.at("scale").size(), 4u);
    const double per_particle = j.at("scale")[0].at("neighbours_per_particle").get<double>();
    EXPECT_GT(per_particle, 30);
    EXPECT_LT(per_particle, 50);
    for (const auto& r : j.at("scale")) {
        EXPECT_DOUBLE_EQ(r.at("neighbours_per_particle").get<double>(), per_particle)
            << r.at("structure");
        EXPECT_GT(r.at("bytes").get<double>(), 0);
        EXPECT_GT(r.at("seconds").get<double>(), 0);
        EXPECT_EQ(r.at("n").get<long>(), 2000);
    }
    EXPECT_EQ(j.at("scale")[0].at("structure"), "hierarchical");
}

// The fig. 5.1 plates are a static obstacle by default; reinsert_plates gives them as
// moving triangles every step (the thesis' setting). The cloth waves: never static.
TEST(AppBenchHash, PlatesAreStaticUnlessReinserted) {
    tomato::bench::BenchHashOptions o;
    o.quick = true;
    o.scale_sizes = {500};
    o.structures = {"uniform"};
    const nlohmann::json a = tomato::bench::benchHash(o);
    o.reinsert_plates = true;
    const nlohmann::json b = tomato::bench::benchHash(o);
    ASSERT_EQ(a.at("scenes").size(), 2u);
    EXPECT_EQ(a.at("scenes")[0].at("name"), "cloth");
    EXPECT_FALSE(a.at("scenes")[0].at("static_mesh").get<bool>());
    EXPECT_TRUE(a.at("scenes")[1].at("static_mesh").get<bool>());
    EXPECT_FALSE(b.at("scenes")[1].at("static_mesh").get<bool>());
    ASSERT_EQ(a.at("scale").size(), 1u);
    EXPECT_EQ(a.at("scale")[0].at("structure"), "uniform");
    o.structures = {"octree"};
    EXPECT_THROW(tomato::bench::benchHash(o), tomato::InputError);
}
