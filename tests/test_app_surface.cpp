// `tomato run` with the fluid surface (docs/surface.md): surface_<frame>.obj with
// normals, the per-frame surface record and the surface stage in report.json, and no
// surface stage when the scene asks for none.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

int tomato(const std::string& args, std::string& output) {
    const std::string cmd = std::string(TOMATO_BINARY) + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return -1;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) output.append(buf.data(), n);
    const int raw = pclose(p);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string scene(const std::string& output_block) {
    return "scene \"drop\" {\n"
           "  duration 0.1 fps 20\n"
           "  fluid \"water\" {\n"
           "    block min -0.04 0.004 -0.04 max 0.04 0.06 0.04 spacing 0.01\n"
           "    solver sph rest_density 1000 stiffness 200 viscosity 0.05 radius 0.02 dt 0.001\n"
           "  }\n"
           "  obstacle \"floor\" { plane point 0 0 0 normal 0 1 0 }\n"
           "  output { " +
           output_block +
           " }\n"
           "}\n";
}

bool hasStage(const nlohmann::json& report, const std::string& name) {
    for (const auto& s : report["stages"])
        if (s["name"] == name) return true;
    return false;
}

}  // namespace

TEST(AppSurface, RunWritesTheSurfaceAndItsReport) {
    const fs::path dir = fs::temp_directory_path() / "tomato_app_surface";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "s.tomato") << scene("ply surface resolution 0.005 visibility on");
    std::string out;
    ASSERT_EQ(tomato("run " + (dir / "s.tomato").string() + " --out " + (dir / "out").string() +
                         " --frames 2 --quiet",
                     out),
              0)
        << out;
    for (const char* f : {"surface_0001.obj", "surface_0002.obj", "surface_0001.ply"})
        EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
    // The OBJ: vertices, as many normals, triangles naming both; nothing below the floor.
    std::ifstream obj(dir / "out" / "surface_0001.obj");
    std::string line;
    int v = 0, vn = 0, f = 0, below = 0;
    while (std::getline(obj, line)) {
        std::istringstream in(line);
        std::string tag;
        in >> tag;
        if (tag == "v") {
            double x, y, z;
            in >> x >> y >> z;
            below += y < -1e-6;
            ++v;
        }
        vn += tag == "vn";
        if (tag == "f") {
            ++f;
            EXPECT_NE(line.find("//"), std::string::npos);
        }
    }
    EXPECT_GT(f, 100);
    EXPECT_EQ(v, vn);
    EXPECT_EQ(below, 0);
    std::ifstream rin(dir / "out" / "report.json");
    const nlohmann::json r = nlohmann::json::parse(rin);
    EXPECT_TRUE(hasStage(r, "surface"));
    ASSERT_EQ(r["frames"].size(), 2u);
    const auto& s = r["frames"][0]["surface"];
    EXPECT_EQ(s["triangles"].get<int>(), f);
    EXPECT_GT(s["volume"].get<double>(), 0);
    EXPECT_GT(s["volume_uncorrected"].get<double>(), 0);
    EXPECT_GT(s["samples_evaluated"].get<long long>(), 0);
    EXPECT_GE(s["samples_corrected"].get<long long>(), 0);
    // The liquid's volume, 1 cm^3 per particle (the field is calibrated so; the liquid
    // spreads and compresses a little in two frames).
    const double filled = r["frames"][0]["fluids"][0]["particles"].get<int>() * 1e-6;
    EXPECT_NEAR(s["volume"].get<double>(), filled, 0.4 * filled);
    // The floor is a membrane: the volume it cut off is given back.
    EXPECT_NEAR(s["volume"].get<double>(), s["volume_uncorrected"].get<double>(),
                0.02 * s["volume_uncorrected"].get<double>());
    fs::remove_all(dir);
}

TEST(AppSurface, NoSurfaceNoStage) {
    const fs::path dir = fs::temp_directory_path() / "tomato_app_nosurface";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "s.tomato") << scene("obj");
    std::string out;
    ASSERT_EQ(tomato("run " + (dir / "s.tomato").string() + " --out " + (dir / "out").string() +
                         " --frames 1 --quiet",
                     out),
              0)
        << out;
    EXPECT_FALSE(fs::exists(dir / "out" / "surface_0001.obj"));
    std::ifstream rin(dir / "out" / "report.json");
    const nlohmann::json r = nlohmann::json::parse(rin);
    EXPECT_FALSE(hasStage(r, "surface"));
    EXPECT_FALSE(r["frames"][0].contains("surface"));
    fs::remove_all(dir);
}
