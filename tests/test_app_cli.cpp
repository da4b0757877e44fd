// The `tomato` command end to end, through the real binary: exit codes, messages, the
// files `run` writes and the report.json contract (docs/user-guide.md).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app_process.h"
#include "rib_checker.h"

namespace fs = std::filesystem;

namespace {

using tomato_test::Result;

// The binary with its output; the child-process code is app_process.h's.
Result tomato(const std::string& args) { return tomato_test::runTomato(args); }

std::string source(const std::string& rel) { return std::string(TOMATO_SOURCE_DIR) + "/" + rel; }

class Cli : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("tomato_cli_" +
                std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string writeScene(const std::string& name, const std::string& text) {
        const auto p = dir_ / name;
        std::ofstream(p) << text;
        return p.string();
    }
    fs::path dir_;
};

nlohmann::json readJson(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

}  // namespace

TEST_F(Cli, CheckAcceptsEverySampleScene) {
    for (const auto& e : fs::directory_iterator(source("scenes"))) {
        if (e.path().extension() != ".tomato") continue;
        const Result r = tomato("check " + e.path().string());
        EXPECT_EQ(r.status, 0) << e.path() << ":\n" << r.output;
        EXPECT_NE(r.output.find("ok"), std::string::npos) << r.output;
    }
}

TEST_F(Cli, CheckRejectsEveryBrokenSceneWithLocation) {
    int seen = 0;
    for (const auto& e : fs::directory_iterator(source("scenes/errors"))) {
        if (e.path().extension() != ".tomato") continue;
        ++seen;
        const Result r = tomato("check " + e.path().string());
        EXPECT_EQ(r.status, 2) << e.path() << ":\n" << r.output;
        // Every diagnostic names the file (file:line:col: error: ...).
        EXPECT_NE(r.output.find(e.path().filename().string()), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("error:"), std::string::npos) << r.output;
    }
    EXPECT_GE(seen, 5);
}

TEST_F(Cli, CheckMissingFileIsBadInput) {
    const Result r = tomato("check " + (dir_ / "missing.tomato").string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("missing.tomato"), std::string::npos) << r.output;
}

TEST_F(Cli, UsageErrorsAreBadInput) {
    EXPECT_EQ(tomato("").status, 2);
    EXPECT_EQ(tomato("frobnicate").status, 2);
    EXPECT_EQ(tomato("run " + source("scenes/handkerchief.tomato")).status, 2);  // --out missing
    EXPECT_EQ(tomato("--help").status, 0);
}

// A bad benchmark option is bad input (2) with a message naming it, and no JSON on
// stdout; not an internal error.
TEST_F(Cli, BadBenchOptionsAreBadInput) {
    const Result tol = tomato("bench sph --quick --match -0.001");
    EXPECT_EQ(tol.status, 2) << tol.output;
    EXPECT_NE(tol.output.find("match tolerances must be > 0"), std::string::npos) << tol.output;
    EXPECT_EQ(tol.output.find("{"), std::string::npos) << tol.output;
    const Result solver = tomato("bench sph --quick --solvers flip");
    EXPECT_EQ(solver.status, 2) << solver.output;
    EXPECT_NE(solver.output.find("unknown solver 'flip'"), std::string::npos) << solver.output;
    EXPECT_EQ(tomato("bench sph --quick --duration -1").status, 2);
}

TEST_F(Cli, RunHandkerchiefWritesFramesAndReport) {
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + source("scenes/handkerchief.tomato") + " --out " +
                            out.string() + " --frames 3 --quiet --threads 1");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(r.output.empty()) << "--quiet printed: " << r.output;
    for (const char* f :
         {"cloth_hanky_0001.obj", "cloth_hanky_0002.obj", "cloth_hanky_0003.obj", "report.json"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_FALSE(fs::exists(out / "cloth_hanky_0004.obj"));

    const auto j = readJson(out / "report.json");
    EXPECT_EQ(j["scene"], "handkerchief");
    EXPECT_EQ(j["status"], "ok");
    EXPECT_EQ(j["threads"], 1);
    EXPECT_GT(j["steps"].get<long long>(), 0);
    EXPECT_NEAR(j["simulated_seconds"].get<double>(), 3.0 / 30.0, 1e-9);
    EXPECT_GT(j["wall_seconds"].get<double>(), 0.0);
    ASSERT_EQ(j["frames"].size(), 3u);
    for (int i = 0; i < 3; ++i) {
        const auto& f = j["frames"][i];
        EXPECT_EQ(f["index"], i + 1);
        EXPECT_NEAR(f["time"].get<double>(), (i + 1) / 30.0, 1e-9);
        for (const char* key : {"kinetic_energy", "potential_energy", "error_estimate",
                                "max_strain", "coupling_steps"})
            EXPECT_TRUE(f.contains(key) && f[key].is_number()) << key;
        // Nothing counts leaks until the contact stage exists: no field, never a made-up 0.
        EXPECT_FALSE(f.contains("leaks"));
        // A cloth-only scene takes one coupling step per frame, the cloth sub-stepping in it.
        EXPECT_EQ(f["coupling_steps"], 1);
        ASSERT_EQ(f["cloths"].size(), 1u);
        EXPECT_GT(f["cloths"][0]["steps"].get<int>(), 1);
    }
    // Falling cloth gains kinetic energy frame over frame.
    EXPECT_GT(j["frames"][2]["kinetic_energy"].get<double>(),
              j["frames"][0]["kinetic_energy"].get<double>());

    // The handkerchief has only a cloth: a cloth stage ran, and no fluid, hash, contact
    // or surface stage did.
    bool cloth = false;
    for (const auto& s : j["stages"]) {
        const std::string name = s["name"];
        EXPECT_TRUE(s["seconds"].is_number());
        if (name == "cloth") cloth = true;
        for (const char* absent :
             {"fluid", "neighbours", "hash", "broad_phase", "contact", "surface"})
            EXPECT_NE(name, absent);
    }
    EXPECT_TRUE(cloth);

    // The OBJ holds 32 x 32 vertices and 2 * 31 * 31 triangles.
    std::ifstream obj(out / "cloth_hanky_0002.obj");
    int v = 0, f = 0;
    for (std::string line; std::getline(obj, line);) {
        if (line.rfind("v ", 0) == 0) ++v;
        if (line.rfind("f ", 0) == 0) ++f;
    }
    EXPECT_EQ(v, 32 * 32);
    EXPECT_EQ(f, 2 * 31 * 31);
}

TEST_F(Cli, RunBadSceneWritesNothing) {
    const std::string scene = writeScene(
        "bad.tomato", "scene \"bad\" {\n  cloth \"c\" { grid 4 4 size 1 1 mass -1 }\n}\n");
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("bad.tomato:2:"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, UnstableRunReportsAndExits3) {
    // Stiff springs, light vertices and a dt far past the explicit limit.
    const std::string scene =
        writeScene("unstable.tomato",
                   "scene \"boom\" {\n  duration 0.5 fps 10\n  cloth \"stiff\" {\n    grid 8 8 "
                   "size 1 1 center 0 1 0\n"
                   "    mass 0.01 stretch 1e6 shear 1e5 bend 1e4 damping none 0\n    pin corners\n"
                   "    integrator symplectic_euler dt 0.01\n    on_instability stop\n  }\n}\n");
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string() + " --quiet");
    EXPECT_EQ(r.status, 3) << r.output;
    const auto j = readJson(out / "report.json");
    EXPECT_EQ(j["status"], "unstable");
    const std::string msg = j["message"];
    EXPECT_NE(msg.find("stiff"), std::string::npos) << msg;
    EXPECT_NE(msg.find("step"), std::string::npos) << msg;
    EXPECT_NE(msg.find("dt"), std::string::npos) << msg;
    EXPECT_NE(msg.find("predicted"), std::string::npos) << msg;
    // No NaN anywhere in what was written.
    for (const auto& e : fs::directory_iterator(out)) {
        std::ifstream in(e.path());
        std::stringstream s;
        s << in.rdbuf();
        EXPECT_EQ(s.str().find("nan"), std::string::npos) << e.path();
        EXPECT_EQ(s.str().find("inf"), std::string::npos) << e.path();
    }
}

TEST_F(Cli, HalveDtRescuesAnExplicitRun) {
    const std::string scene = writeScene(
        "halve.tomato",
        "scene \"halve\" {\n  duration 0.2 fps 10\n  cloth \"c\" {\n    grid 8 8 size 1 1 center 0 "
        "1 0\n"
        "    mass 0.1 stretch 5000 shear 500 bend 50 damping projected 0.01\n    pin corners\n"
        "    integrator symplectic_euler dt 0.01\n    on_instability halve_dt\n  }\n}\n");
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string() + " --quiet");
    EXPECT_EQ(r.status, 0) << r.output;
    const auto j = readJson(out / "report.json");
    EXPECT_EQ(j["status"], "ok");
    ASSERT_FALSE(j["events"].empty());
    EXPECT_NE(j["events"][0].get<std::string>().find("halved"), std::string::npos);
}

TEST_F(Cli, ImplicitFallbackSwitchesIntegrator) {
    const std::string scene = writeScene(
        "implicit.tomato",
        "scene \"implicit\" {\n  duration 0.2 fps 10\n  cloth \"c\" {\n    grid 8 8 size 1 1 "
        "center 0 1 0\n"
        "    mass 0.1 stretch 5000 shear 500 bend 50 damping projected 0.01\n    pin corners\n"
        "    integrator symplectic_euler dt 0.01\n    on_instability implicit\n  }\n}\n");
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string() + " --quiet");
    EXPECT_EQ(r.status, 0) << r.output;
    const auto j = readJson(out / "report.json");
    ASSERT_FALSE(j["events"].empty());
    EXPECT_NE(j["events"][0].get<std::string>().find("backward_euler"), std::string::npos);
}

TEST_F(Cli, ThreadsGiveEqualResults) {
    const fs::path a = dir_ / "a", b = dir_ / "b";
    const std::string scene = source("scenes/handkerchief.tomato");
    ASSERT_EQ(
        tomato("run " + scene + " --out " + a.string() + " --frames 2 --quiet --threads 1").status,
        0);
    ASSERT_EQ(
        tomato("run " + scene + " --out " + b.string() + " --frames 2 --quiet --threads 2").status,
        0);
    std::ifstream fa(a / "cloth_hanky_0002.obj"), fb(b / "cloth_hanky_0002.obj");
    std::stringstream sa, sb;
    sa << fa.rdbuf();
    sb << fb.rdbuf();
    EXPECT_EQ(sa.str(), sb.str());
}

TEST_F(Cli, RunFluidSceneWritesPlyAndFluidStage) {
    // A small block of water in a tank with a sphere obstacle: fluid stage, PLY per frame,
    // per-frame fluid records; no cloth stage.
    const std::string scene =
        writeScene("water.tomato",
                   "scene \"water\" {\n  duration 0.1 fps 20\n  fluid \"w\" {\n"
                   "    block min 0.02 0.02 0.02 max 0.1 0.1 0.1 spacing 0.01\n"
                   "    solver sph rest_density 1000 stiffness 1000 viscosity 0.01 radius 0.02 dt "
                   "0.0005\n  }\n"
                   "  obstacle \"tank\" { box min 0 0 0 max 0.3 0.3 0.12 inside }\n"
                   "  obstacle \"ball\" { sphere center 0.2 0.05 0.06 radius 0.03 }\n"
                   "  output { ply }\n}\n");
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string() + " --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(out / "fluid_w_0001.ply"));
    EXPECT_TRUE(fs::exists(out / "fluid_w_0002.ply"));
    EXPECT_FALSE(fs::exists(out / "fluid_w_0003.ply"));
    const auto j = readJson(out / "report.json");
    bool fluid = false;
    for (const auto& s : j["stages"]) {
        if (s["name"] == "fluid") fluid = true;
        EXPECT_NE(s["name"], "cloth");
    }
    EXPECT_TRUE(fluid);
    ASSERT_EQ(j["frames"].size(), 2u);
    const auto& f = j["frames"][1]["fluids"];
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0]["name"], "w");
    EXPECT_EQ(f[0]["particles"], 8 * 8 * 8);  // one particle per 1 cm cell of the 8 cm block
    EXPECT_GT(f[0]["steps"].get<int>(), 0);
    EXPECT_LE(f[0]["dt_max"].get<double>(), 0.0005 + 1e-12);
    // The block starts at rest and falls: the first frame already has kinetic energy.
    EXPECT_GT(j["frames"][0]["kinetic_energy"].get<double>(), 0.0);
}

// RIB export (io/rib_writer.h): `output { rib }` and `--rib` write frame_<frame>.rib,
// one per frame, that the strict checker accepts, all seen through the same camera.
namespace {
std::string lineWith(const std::string& text, const std::string& start) {
    const auto at = text.find(start);
    return at == std::string::npos ? "" : text.substr(at, text.find('\n', at) - at);
}
}  // namespace

TEST_F(Cli, RunWritesRibFrames) {
    const std::string scene =
        writeScene("rib.tomato",
                   "scene \"rib\" {\n  duration 0.1 fps 20\n"
                   "  cloth \"c\" { grid 4 4 size 0.2 0.2 center 0.15 0.25 0.06 pin 0 3 }\n"
                   "  fluid \"w\" {\n    block min 0.02 0.02 0.02 max 0.1 0.1 0.1 spacing 0.01\n"
                   "    solver sph rest_density 1000 stiffness 1000 viscosity 0.01 radius 0.02 dt "
                   "0.0005\n  }\n"
                   "  obstacle \"tank\" { box min 0 0 0 max 0.3 0.3 0.12 inside }\n"
                   "  output { rib }\n}\n");
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string() + " --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    std::string camera;
    for (int f = 1; f <= 2; ++f) {
        const std::string name = f == 1 ? "frame_0001" : "frame_0002";
        ASSERT_TRUE(fs::exists(out / (name + ".rib")));
        std::ifstream in(out / (name + ".rib"));
        const std::string text((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
        const rib::Report rep = rib::check(text);
        EXPECT_TRUE(rep.ok()) << rep.str();
        ASSERT_EQ(rep.displays.size(), 1u);
        EXPECT_EQ(rep.displays[0], name + "_rib.png");  // apart from OpenGL's frame_<frame>.png
        EXPECT_EQ(rep.count("PointsPolygons"), 2);      // the cloth, the tank
        EXPECT_EQ(rep.count("Points"), 1);              // the water
        const std::string view = lineWith(text, "ConcatTransform");
        if (f == 1) camera = view;
        EXPECT_EQ(view, camera) << "the view moved between frames";
    }
    EXPECT_FALSE(fs::exists(out / "frame_0003.rib"));
    EXPECT_FALSE(fs::exists(out / "cloth_c_0001.obj"));  // the output block lists what is on
}

TEST_F(Cli, RunRibFlagAddsRibToTheSceneOutputs) {
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + source("scenes/handkerchief.tomato") + " --out " +
                            out.string() + " --frames 1 --rib --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(out / "cloth_hanky_0001.obj"));
    ASSERT_TRUE(fs::exists(out / "frame_0001.rib"));
    std::ifstream in(out / "frame_0001.rib");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const rib::Report rep = rib::check(text);
    EXPECT_TRUE(rep.ok()) << rep.str();
    EXPECT_EQ(rep.width, 640);  // the scene's png size, 640 x 480 by default
    EXPECT_EQ(rep.height, 480);
    EXPECT_FALSE(fs::exists(out / "frame_0002.rib"));
}

TEST_F(Cli, RunRibCausticsWritesTwoPassesAndTheShader) {
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + source("scenes/hydrostatic.tomato") + " --out " +
                            out.string() + " --frames 1 --rib-caustics --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_TRUE(fs::exists(out / "causticlight.sl"));
    std::ifstream in(out / "frame_0001.rib");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const rib::Report rep = rib::check(text);
    EXPECT_TRUE(rep.ok()) << rep.str();
    EXPECT_EQ(rep.count("FrameBegin"), 2);  // the photon pass, then the beauty pass
    EXPECT_NE(text.find("\"causticmap\" \"frame_0001.cpm\""), std::string::npos);
    EXPECT_NE(text.find("LightSource \"causticlight\""), std::string::npos);
}

TEST_F(Cli, FluidStartingOutsideItsTankIsBadInput) {
    const std::string scene = writeScene(
        "outside.tomato",
        "scene \"outside\" {\n  fluid \"w\" {\n    block min 0.5 0.5 0.5 max 0.6 0.6 0.6 spacing "
        "0.02\n"
        "    radius 0.04\n  }\n  obstacle \"tank\" { box min 0 0 0 max 0.3 0.3 0.3 inside }\n}\n");
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("outside.tomato:2:"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
}

// ---- one error contract: bad input exits 2, says where and what to do, writes nothing

namespace {

// Nothing at all under `out`: no folder, or an empty one.
void expectNothingWritten(const fs::path& out) {
    if (!fs::exists(out)) return;
    ASSERT_TRUE(fs::is_directory(out));
    for (const auto& e : fs::directory_iterator(out)) ADD_FAILURE() << "written: " << e.path();
}

void expectHas(const std::string& text, const std::string& fragment) {
    EXPECT_NE(text.find(fragment), std::string::npos) << "no \"" << fragment << "\" in:\n" << text;
}

}  // namespace

TEST_F(Cli, RunOutIsAnExistingFileIsBadInput) {
    const fs::path file = dir_ / "afile";
    std::ofstream(file) << "keep me\n";
    const Result r =
        tomato("run " + source("tests/data/scenes/small_sheet.tomato") + " --out " + file.string());
    EXPECT_EQ(r.status, 2) << r.output;
    expectHas(r.output, file.string());
    expectHas(r.output, "not a folder");
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    EXPECT_EQ(s.str(), "keep me\n");
    // Nothing beside it either (no report.json next to the file).
    EXPECT_FALSE(fs::exists(dir_ / "report.json"));
}

TEST_F(Cli, RunOutUnderAFileIsBadInput) {
    const fs::path file = dir_ / "afile";
    std::ofstream(file) << "keep me\n";
    const Result r = tomato("run " + source("tests/data/scenes/small_sheet.tomato") + " --out " +
                            (file / "sub").string());
    EXPECT_EQ(r.status, 2) << r.output;
    expectHas(r.output, (file / "sub").string());
    expectHas(r.output, "cannot create the output folder");
}

namespace {
// A scene whose cloth "hanky" takes its mesh from tests/data; the `mesh` keyword is at 3:5.
std::string meshClothScene(const std::string& mesh, const std::string& extra = "") {
    return "scene \"s\" {\n  cloth \"hanky\" {\n    mesh \"" + source("tests/data/meshes/" + mesh) +
           "\"" + extra + "\n  }\n}\n";
}
}  // namespace

TEST_F(Cli, MeshWithARepeatedVertexIsLocated) {
    const std::string scene = writeScene("repeat.tomato", meshClothScene("repeated_vertex.obj"));
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    expectHas(r.output, "repeat.tomato:3:5: error:");
    expectHas(r.output, "cloth \"hanky\"");
    expectHas(r.output, "repeated_vertex.obj");
    expectHas(r.output, "triangle 1");
    expectHas(r.output, "remove");
    expectNothingWritten(out);
}

TEST_F(Cli, GarbageMeshIsLocated) {
    const std::string scene = writeScene("garbage.tomato", meshClothScene("garbage.obj"));
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    expectHas(r.output, "garbage.tomato:3:5: error:");
    expectHas(r.output, "cloth \"hanky\"");
    expectHas(r.output, "garbage.obj");
    expectHas(r.output, "expected");  // what the file should be
    expectNothingWritten(out);
}

TEST_F(Cli, UnreadableMeshIsLocated) {
    const fs::path mesh = dir_ / "locked.obj";
    std::ofstream(mesh) << "v 0 0 0\nv 1 0 0\nv 1 0 1\nf 1 2 3\n";
    fs::permissions(mesh, fs::perms::none);
    if (std::ifstream(mesh).good())
        GTEST_SKIP() << "running as root: permissions do not stop reading";
    const std::string scene = writeScene(
        "locked.tomato", "scene \"s\" {\n  cloth \"hanky\" {\n    mesh \"locked.obj\"\n  }\n}\n");
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    expectHas(r.output, "locked.tomato:3:5: error:");
    expectHas(r.output, "cloth \"hanky\"");
    expectHas(r.output, "permissions");
    expectNothingWritten(out);
}

TEST_F(Cli, PinPastTheMeshIsLocated) {
    // quad.obj has 4 vertices; the `pin` keyword is at 4:5.
    const std::string scene =
        writeScene("pins.tomato", meshClothScene("../scenes/meshes/quad.obj", "\n    pin 0 9"));
    const fs::path out = dir_ / "out";
    const Result r = tomato("run " + scene + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    expectHas(r.output, "pins.tomato:4:5: error:");
    expectHas(r.output, "cloth \"hanky\"");
    expectHas(r.output, "quad.obj");
    expectHas(r.output, "pin index 9");
    expectHas(r.output, "0..3");
    expectNothingWritten(out);
}

TEST_F(Cli, CheckStudyAndStabilityLocateMeshErrorsToo) {
    const std::string scene = writeScene("repeat.tomato", meshClothScene("repeated_vertex.obj"));
    for (const char* command : {"check ", "study --json ", "stability --json "}) {
        const Result r = tomato(command + scene);
        EXPECT_EQ(r.status, 2) << command << r.output;
        expectHas(r.output, "repeat.tomato:3:5: error: cloth \"hanky\"");
    }
}

TEST_F(Cli, BadRunNumbersAndMissingSceneAreBadInput) {
    const std::string scene = source("tests/data/scenes/small_sheet.tomato");
    const fs::path out = dir_ / "out";
    for (const std::string& args :
         {std::string("--frames 0"), std::string("--frames -3"), std::string("--threads 0")}) {
        const Result r = tomato("run " + scene + " --out " + out.string() + " " + args);
        EXPECT_EQ(r.status, 2) << args << ":\n" << r.output;
        expectHas(r.output, args.substr(0, args.find(' ')));
        expectHas(r.output, ">= 1");
        EXPECT_FALSE(fs::exists(out)) << args;
    }
    const std::string missing = (dir_ / "no_such_scene.tomato").string();
    const Result r = tomato("run " + missing + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    expectHas(r.output, missing);
    expectHas(r.output, "no such file");
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, JobsBelowOneIsBadInput) {
    for (const char* command : {"study", "stability"}) {
        const Result r =
            tomato(std::string(command) + " " + source("tests/data/scenes/small_sheet.tomato") +
                   " --json --jobs 0");
        EXPECT_EQ(r.status, 2) << command << ":\n" << r.output;
        expectHas(r.output, "--jobs must be >= 1");
    }
}
