// `tomato run --png` end to end through the real binary: frame_<frame>.png at the
// scene's size, the render stage and per-frame render seconds in report.json only when
// frames were drawn, and the clear error (exit 2, nothing written) when no OpenGL
// backend works (docs/rendering.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app_process.h"

namespace fs = std::filesystem;

namespace {

using tomato_test::Result;

Result tomato(const std::string& args, const std::string& env = "") {
    return tomato_test::runTomato(args, env);
}

class RunPng : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("tomato_png_" +
                std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        scene_ = (dir_ / "tiny.tomato").string();
        std::ofstream(scene_) << "scene \"tiny\" { duration 0.1 fps 30\n"
                                 "  cloth \"c\" { grid 6 6 size 0.3 0.3 center 0 1 0 pin corners\n"
                                 "    integrator symplectic_euler dt 0.0005 }\n"
                                 "  output { obj png 96 64 color velocity }\n}\n";
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
    std::string scene_;
};

nlohmann::json readJson(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

// Width and height from the PNG header.
std::pair<int, int> pngSize(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    unsigned char h[24] = {};
    in.read(reinterpret_cast<char*>(h), 24);
    return {(h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19],
            (h[20] << 24) | (h[21] << 16) | (h[22] << 8) | h[23]};
}

}  // namespace

TEST_F(RunPng, WritesOneFramePerFrameAtTheScenesSize) {
    const auto out = dir_ / "out";
    const Result r = tomato("run " + scene_ + " --out " + out.string() + " --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* f : {"frame_0001.png", "frame_0002.png", "frame_0003.png"}) {
        ASSERT_TRUE(fs::exists(out / f)) << f;
        EXPECT_EQ(pngSize(out / f), std::make_pair(96, 64));
    }
    EXPECT_FALSE(fs::exists(out / "frame_0004.png"));
    const auto j = readJson(out / "report.json");
    bool render = false;
    for (const auto& s : j["stages"]) render = render || s["name"] == "render";
    EXPECT_TRUE(render) << j["stages"];
    for (const auto& f : j["frames"]) {
        ASSERT_TRUE(f.contains("render_seconds")) << f;
        EXPECT_GT(f["render_seconds"].get<double>(), 0.0);
    }
}

TEST_F(RunPng, NoRenderStageWithoutPng) {
    const auto out = dir_ / "out";
    const Result r =
        tomato("run " + std::string(TOMATO_SOURCE_DIR) +
               "/scenes/handkerchief.tomato --frames 1 --out " + out.string() + " --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto j = readJson(out / "report.json");
    for (const auto& s : j["stages"]) EXPECT_NE(s["name"], "render");
    for (const auto& f : j["frames"]) EXPECT_FALSE(f.contains("render_seconds"));
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_NE(e.path().extension(), ".png") << e.path();
}

TEST_F(RunPng, PngFlagRendersASceneWithoutPngAndBothBackendsAgree) {
    const std::string hanky = std::string(TOMATO_SOURCE_DIR) + "/scenes/handkerchief.tomato";
    const Result a = tomato("run " + hanky + " --frames 2 --png --gl egl --out " +
                            (dir_ / "egl").string() + " --quiet");
    ASSERT_EQ(a.status, 0) << a.output;
    const Result b = tomato("run " + hanky + " --frames 2 --png --gl osmesa --out " +
                            (dir_ / "osmesa").string() + " --quiet");
    ASSERT_EQ(b.status, 0) << b.output;
    EXPECT_EQ(pngSize(dir_ / "egl" / "frame_0002.png"), std::make_pair(640, 480));
    std::ifstream ea(dir_ / "egl" / "frame_0002.png", std::ios::binary),
        eb(dir_ / "osmesa" / "frame_0002.png", std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(ea)), {}),
        sb((std::istreambuf_iterator<char>(eb)), {});
    EXPECT_EQ(sa, sb) << "both backends are llvmpipe here";
}

TEST_F(RunPng, AnUnavailableBackendExitsTwoAndWritesNothing) {
    const auto out = dir_ / "out";
    const Result r =
        tomato("run " + scene_ + " --gl egl --out " + out.string(), "TOMATO_GL_DISABLE=egl");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("no off-screen OpenGL 3.3 context for --gl egl"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(out)) << "the output folder was created";
    const Result bad = tomato("run " + scene_ + " --gl glx --out " + out.string());
    EXPECT_EQ(bad.status, 2) << bad.output;
    EXPECT_FALSE(fs::exists(out));
}
