// `tomato run` with surface maps (docs/contact.md "Maps"): a mapped mesh without texture
// coordinates is an input error naming the obstacle, the mesh and what to do, at the
// `maps` keyword; the run exits with status 2 and writes nothing. The strainer scene runs
// and reports no leak.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "app_process.h"

namespace {

using namespace tomato_test;

const std::string kRoot = TOMATO_SOURCE_DIR;

TEST(AppMaps, AMappedMeshWithoutUvsExitsTwoNamingTheMesh) {
    const fs::path dir = fs::path(::testing::TempDir()) / "tomato_app_maps_no_uvs";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path scene = dir / "no_uvs.tomato";
    std::ofstream(scene) << "scene \"no_uvs\" {\n"
                            "  fluid \"w\" { block min 0 1 0 max 0.05 1.05 0.05 spacing 0.01 }\n"
                            "  obstacle \"table\" { mesh \""
                         << kRoot << "/tests/data/scenes/meshes/quad.obj\" maps \"" << kRoot
                         << "/scenes/maps/strainer.png\" }\n}\n";
    const fs::path out = dir / "out";
    const Result r = runTomato("run " + scene.string() + " --out " + out.string() + " --quiet");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("no_uvs.tomato:3:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("obstacle \"table\""), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("quad.obj' has no texture coordinates"), std::string::npos) << r.output;
    EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out));
    fs::remove_all(dir);
}

TEST(AppMaps, TheStrainerRunsWithNoLeak) {
    const fs::path out = fs::path(::testing::TempDir()) / "tomato_app_maps_strainer";
    fs::remove_all(out);
    const Result r = runTomato("run " + kRoot + "/scenes/strainer.tomato --out " + out.string() +
                               " --frames 6 --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(readFile(out / "report.json"));
    ASSERT_EQ(j["frames"].size(), 6u);
    long long contacts = 0;
    for (const auto& f : j["frames"]) {
        EXPECT_EQ(f["leaks"].get<long long>(), 0) << f.dump();
        contacts += f["contacts"].get<long long>();
    }
    EXPECT_GT(contacts, 0);  // the water reached the sheet
    fs::remove_all(out);
}

}  // namespace
