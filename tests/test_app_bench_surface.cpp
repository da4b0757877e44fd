// `tomato bench surface --json --quick`: the report's shape (bench/harness/bench_surface.h),
// and that every method meshes the same liquid (ours: the same triangles with and without
// the shared lists).
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "harness/bench_surface.h"

TEST(BenchSurface, QuickReportHasEveryRunAndField) {
    tomato::bench::BenchSurfaceOptions o;
    o.quick = true;
    o.threads = {1};
    const nlohmann::json j = tomato::bench::benchSurface(o);
    ASSERT_TRUE(j.contains("openvdb"));
    const std::size_t methods = j["openvdb"].get<bool>() ? 4 : 3;
    ASSERT_EQ(j["runs"].size(), 2 * methods);  // two voxels
    std::map<std::string, long long> triangles;
    for (const auto& r : j["runs"]) {
        for (const char* k : {"particles", "voxel", "method", "threads", "seconds", "triangles",
                              "samples_evaluated", "peak_bytes"})
            EXPECT_TRUE(r.contains(k)) << k;
        EXPECT_GT(r["seconds"].get<double>(), 0.0);
        EXPECT_GT(r["triangles"].get<long long>(), 0);
        EXPECT_GT(r["peak_bytes"].get<long long>(), 0);
        triangles[r["method"].get<std::string>() + " " + std::to_string(r["voxel"].get<double>())] =
            r["triangles"].get<long long>();
        if (r["method"] != "openvdb") {
            EXPECT_GT(r["samples_evaluated"].get<long long>(), 0);
        }
    }
    for (const auto& r : j["runs"]) {
        if (r["method"] != "hash") continue;
        const std::string v = std::to_string(r["voxel"].get<double>());
        EXPECT_EQ(triangles["naive " + v], triangles["hash " + v]);
        EXPECT_GT(triangles["hash_visibility " + v],
                  triangles["hash " + v]);  // lids on the membrane
    }
}
