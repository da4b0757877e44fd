// `tomato bench render --json --quick`: the report's shape (bench/harness/bench_render.h),
// every timing positive, and a bad option is exit 2 with nothing on stdout.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "app/bench_command.h"
#include "harness/bench_render.h"

TEST(BenchRender, QuickReportHasEveryRunAndField) {
    tomato::bench::BenchRenderOptions o;
    o.quick = true;
    const nlohmann::json j = tomato::bench::benchRender(o);
    ASSERT_TRUE(j.contains("renderer"));
    ASSERT_EQ(j["runs"].size(), 2u);  // two scenes, one size, one thread count
    for (const auto& r : j["runs"]) {
        for (const char* k : {"scene", "width", "height", "llvmpipe_threads", "backend",
                              "particles", "cloth_vertices", "frames", "render_seconds",
                              "png_seconds", "frame_seconds", "frame_seconds_min", "png_bytes"})
            EXPECT_TRUE(r.contains(k)) << k;
        EXPECT_GT(r["render_seconds"].get<double>(), 0.0);
        EXPECT_GT(r["png_bytes"].get<int>(), 0);
    }
    EXPECT_GT(j["runs"][1]["particles"].get<int>(), 1000);
}

TEST(BenchRender, ABadBackendIsBadInput) {
    tomato::app::BenchCommand c;
    c.what = "render";
    c.render.quick = true;
    c.render.gl = "glx";
    std::ostringstream out, err;
    EXPECT_EQ(tomato::app::runBench(c, out, err, false), 2);
    EXPECT_TRUE(out.str().empty());
    EXPECT_NE(err.str().find("--gl must be auto, egl or osmesa"), std::string::npos) << err.str();
}
