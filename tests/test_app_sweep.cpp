// `tomato sweep`: expansion into variants (counts, a path to every kind of value, bad
// paths and values refused), the sweep folder, the local and parallel runners, the Slurm
// script of --dry-run, and `tomato sweep collect` on complete, partial and failed sweeps.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/sweep.h"
#include "app_process.h"
#include "core/error.h"
#include "scene/scene_parser.h"
#include "scene/scene_writer.h"

using namespace tomato;
using namespace tomato::app;
using namespace tomato_test;

namespace {

// A cloth, a fluid with two emitters, obstacles, a camera, a light and outputs: a path
// to every kind of block.
const char* kScene = R"(scene "kinds" {
  duration 0.2  fps 10  gravity 0 -9.81 0
  cloth "sheet" {
    grid 5 5 size 0.4 0.4 center 0 1 0
    mass 0.1 stretch 500 shear 50 bend 5 damping projected 0.01
    pin corners
    integrator symplectic_euler dt 0.001
  }
  fluid "water" {
    block min -0.05 0.1 -0.05 max 0.05 0.2 0.05 spacing 0.025
    sphere center 0.2 0.2 0 radius 0.03 spacing 0.025
    solver dfsph rest_density 1000 viscosity 0.01 radius 0.05 dt 0.005
  }
  obstacle "tank" { box min -0.5 0 -0.5 max 0.5 1.5 0.5 inside }
  camera { eye 0 1 2 target 0 0.5 0 fov 45 }
  light { position 1 2 1 intensity 1 }
  output { obj }
}
)";

std::string baseText() { return writeScene(parseSceneString(kScene, "kinds.tomato")); }

SceneDesc set(const std::string& path, const std::string& value) {
    return parseSceneString(setSceneValue(baseText(), "kinds.tomato", path, value), "v.tomato");
}

}  // namespace

TEST(SweepExpansion, PathsReachEveryKindOfValue) {
    EXPECT_EQ(set("duration", "0.5").duration, 0.5);
    EXPECT_EQ(set("scene.fps", "24").fps, 24);
    EXPECT_EQ(set("gravity", "0 -3 1").gravity, Vec3(0, -3, 1));
    EXPECT_EQ(set("cloth.sheet.stretch", "1234").cloths[0].material.stretch, 1234);
    EXPECT_EQ(set("cloth.sheet.dt", "0.0005").cloths[0].integrator.dt, 0.0005);
    EXPECT_EQ(set("cloth.sheet.integrator", "backward_euler").cloths[0].integrator.kind,
              cloth::IntegratorKind::BackwardEuler);
    // A keyword of a word and a number: a number replaces the number, a word the word.
    const SceneDesc damp = set("cloth.sheet.damping", "0.2");
    EXPECT_EQ(damp.cloths[0].material.damping, 0.2);
    EXPECT_EQ(damp.cloths[0].material.damping_model, cloth::DampingModel::Projected);
    EXPECT_EQ(set("cloth.sheet.filter", "0.5").cloths[0].integrator.filter, 0.5);
    EXPECT_EQ(set("cloth.sheet.grid", "7 8").cloths[0].grid_nx, 7);
    EXPECT_EQ(set("cloth.sheet.pin", "0 4").cloths[0].pins, (std::vector<int>{0, 4}));
    EXPECT_EQ(set("fluid.water.viscosity", "0.02").fluids[0].settings.viscosity, 0.02);
    EXPECT_EQ(set("fluid.water.radius", "0.06").fluids[0].settings.radius, 0.06);
    EXPECT_EQ(set("fluid.water.solver", "sph").fluids[0].settings.solver, fluid::SolverKind::SPH);
    EXPECT_EQ(
        set("fluid.water.emitter1.velocity", "0 -1 0").fluids[0].emitters[0].settings.velocity,
        Vec3(0, -1, 0));
    EXPECT_EQ(set("fluid.water.emitter2.radius", "0.04").fluids[0].emitters[1].settings.radius,
              0.04);
    // The fluid's radius is not the sphere emitter's.
    EXPECT_EQ(set("fluid.water.emitter2.radius", "0.04").fluids[0].settings.radius, 0.05);
    EXPECT_EQ(set("obstacle.tank.max", "1 2 1").obstacles[0].max, Vec3(1, 2, 1));
    EXPECT_EQ(set("camera.fov", "30").camera->fov, 30);
    EXPECT_EQ(set("light.1.intensity", "0.5").lights[0].intensity, 0.5);
    // A value the writer leaves out (no texture) is added.
    const std::string png = source("tests/data/scenes/maps/friction.png");
    EXPECT_EQ(set("cloth.sheet.texture", png).cloths[0].texture, png);
    // Everything else is the base scene.
    SceneDesc expected = parseSceneString(kScene, "kinds.tomato");
    expected.cloths[0].material.stretch = 1234;
    EXPECT_EQ(set("cloth.sheet.stretch", "1234"), expected);
}

TEST(SweepExpansion, TheProductOfTheValuesLastVaryingFastest) {
    const std::vector<SweepSetting> s = {parseSweepSetting("cloth.sheet.stretch=100,200,300"),
                                         parseSweepSetting("cloth.sheet.dt=0.001,0.0005")};
    const auto v = expandSweep(baseText(), "kinds.tomato", s);
    ASSERT_EQ(v.size(), 6u);
    for (std::size_t k = 0; k < v.size(); ++k) {
        EXPECT_EQ(v[k].index, int(k) + 1);
        const SceneDesc d = parseSceneString(v[k].text, "v.tomato");
        EXPECT_EQ(d.cloths[0].material.stretch, 100.0 * (1 + k / 2)) << k;
        EXPECT_EQ(d.cloths[0].integrator.dt, k % 2 ? 0.0005 : 0.001) << k;
        EXPECT_EQ(v[k].parameters[0].second, std::to_string(100 * (1 + k / 2))) << k;
    }
    EXPECT_EQ(variantId(7), "0007");
}

TEST(SweepExpansion, BadPathsAndValuesAreRefusedNamingThePath) {
    auto refused = [](const std::string& path, const std::string& value) {
        try {
            setSceneValue(baseText(), "kinds.tomato", path, value);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    for (const auto& [path, value, says] :
         std::vector<std::tuple<std::string, std::string, std::string>>{
             {"cloth.hanky.stretch", "1", "no cloth named 'hanky' (it has: sheet)"},
             {"cloth.sheet.stiffness", "1", "has no value 'stiffness'"},
             {"fluid.water.emitter3.spacing", "0.1", "2 emitter(s), not 3"},
             {"fluid.water.emitter1.spacing", "0.02", "the same spacing"},
             {"planet.x", "1", "unknown kind 'planet'"},
             {"cloth.sheet.stretch", "abc", "refused"},
             {"cloth.sheet.stretch", "-5", "refused"},
             {"cloth.sheet.integrator", "leapfrog", "refused"},
             {"fluid.water.viscosity", "-1", "refused"},
             {"duration", "0", "refused"},
             {"obstacle.tank.inside", "1", "flag"},
         }) {
        const std::string msg = refused(path, value);
        EXPECT_NE(msg.find("--set " + path), std::string::npos) << path << ": " << msg;
        EXPECT_NE(msg.find(says), std::string::npos) << path << ": " << msg;
    }
    EXPECT_THROW(parseSweepSetting("cloth.sheet.stretch"), InputError);
    EXPECT_THROW(parseSweepSetting("cloth.sheet.stretch=1,,2"), InputError);
}

class Sweep : public TempDirTest {};

TEST_F(Sweep, CommandWritesVariantsManifestAndRunsLocally) {
    const fs::path scene = dir_ / "kinds.tomato";
    writeFile(scene, kScene);
    const fs::path out = dir_ / "sweep";
    const Result r =
        runTomato("sweep " + scene.string() +
                  " --set cloth.sheet.stretch=400,800 --set fluid.water.viscosity=0.01,0.02"
                  " --out " +
                  out.string() + " --jobs 2 --checkpoint-every 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto manifest = nlohmann::json::parse(readFile(out / "sweep.json"));
    ASSERT_EQ(manifest["variants"].size(), 4u);
    EXPECT_EQ(manifest["parameters"][1], "fluid.water.viscosity");
    EXPECT_EQ(manifest["variants"][2]["parameters"]["cloth.sheet.stretch"], "800");
    for (int i = 1; i <= 4; ++i) {
        const std::string id = variantId(i);
        const fs::path variant = out / "variants" / (id + ".tomato");
        EXPECT_EQ(runTomato("check " + variant.string()).status, 0) << id;
        const auto report = nlohmann::json::parse(readFile(out / "runs" / id / "report.json"));
        EXPECT_EQ(report["status"], "ok") << id;
        EXPECT_EQ(report["frames"].size(), 2u);
        EXPECT_TRUE(fs::exists(out / "runs" / id / "cloth_sheet_0002.obj"));
    }
    // The same variant run by hand gives the same cloth as the sweep's run.
    EXPECT_EQ(runTomato("run " + (out / "variants" / "0003.tomato").string() + " --out " +
                        (dir_ / "by_hand").string() + " --threads 1 --quiet")
                  .status,
              0);
    EXPECT_EQ(readFile(dir_ / "by_hand" / "cloth_sheet_0002.obj"),
              readFile(out / "runs" / "0003" / "cloth_sheet_0002.obj"));

    const Result c = runTomato("sweep collect " + out.string());
    ASSERT_EQ(c.status, 0) << c.output;
    const auto results = nlohmann::json::parse(readFile(out / "results.json"));
    ASSERT_EQ(results["rows"].size(), 4u);
    EXPECT_EQ(results["complete"], 4);
    const auto report = nlohmann::json::parse(readFile(out / "runs" / "0002" / "report.json"));
    const auto& row = results["rows"][1];
    EXPECT_EQ(row["status"], "ok");
    EXPECT_EQ(row["steps"], report["steps"]);
    EXPECT_EQ(row["final_energy"].get<double>(),
              report["frames"][1]["kinetic_energy"].get<double>() +
                  report["frames"][1]["potential_energy"].get<double>());
    // A cloth and a fluid: the runs have a contact stage, and the row sums its leaks.
    ASSERT_TRUE(report["frames"][0].contains("leaks"));
    long long leaks = 0;
    for (const auto& f : report["frames"]) leaks += f["leaks"].get<long long>();
    EXPECT_EQ(row["leaks"].get<long long>(), leaks);
    const std::string csv = readFile(out / "results.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "id,cloth.sheet.stretch,fluid.water.viscosity,status,wall_seconds,steps,final_energy,"
              "max_error_estimate,leaks,reason");
    EXPECT_NE(csv.find("\n0004,800,0.02,ok,"), std::string::npos) << csv;

    // --plot X Y draws a PNG of Y against X; an unknown column is bad input.
    if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
        const Result p =
            runTomato("sweep collect " + out.string() + " --plot cloth.sheet.stretch final_energy");
        ASSERT_EQ(p.status, 0) << p.output;
        const std::string png = readFile(out / "plot_final_energy_vs_cloth_sheet_stretch.png");
        EXPECT_EQ(png.substr(0, 4), "\x89PNG");
        EXPECT_EQ(
            runTomato("sweep collect " + out.string() + " --plot nothing final_energy").status, 2);
    }
    // A second sweep into the same folder is refused.
    EXPECT_EQ(
        runTomato("sweep " + scene.string() + " --set duration=1 --out " + out.string()).status, 2);
}

// A cloth alone has no contact stage: its runs report no leaks, and the row's `leaks` is
// empty (null), not 0, which would claim that leaks were counted.
TEST_F(Sweep, CollectLeavesLeaksEmptyWithoutAContactStage) {
    const fs::path scene = dir_ / "sheet.tomato";
    writeFile(scene,
              "scene \"sheet\" {\n  duration 0.1  fps 20\n  cloth \"sheet\" {\n"
              "    grid 4 4 size 0.2 0.2 center 0 1 0  mass 0.05  stretch 200 shear 20 bend 2\n"
              "    pin 0 3\n    integrator symplectic_euler dt 0.001\n  }\n}\n");
    const fs::path out = dir_ / "sweep";
    const Result r =
        runTomato("sweep " + scene.string() + " --set cloth.sheet.stretch=200,300 --out " +
                  out.string() + " --jobs 1 --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    ASSERT_EQ(runTomato("sweep collect " + out.string()).status, 0);
    const auto results = nlohmann::json::parse(readFile(out / "results.json"));
    ASSERT_EQ(results["rows"].size(), 2u);
    for (const auto& row : results["rows"]) {
        EXPECT_EQ(row["status"], "ok");
        EXPECT_TRUE(row["leaks"].is_null()) << row.dump();
    }
    const auto report = nlohmann::json::parse(readFile(out / "runs" / "0001" / "report.json"));
    EXPECT_FALSE(report["frames"][0].contains("leaks"));
}

TEST_F(Sweep, CollectListsMissingAndFailedRunsWithTheirReason) {
    const fs::path scene = dir_ / "kinds.tomato";
    writeFile(scene, kScene);
    const fs::path out = dir_ / "sweep";
    // dt 0.05 on the stiff sheet goes unstable (exit 3, status "unstable").
    ASSERT_EQ(
        runTomato("sweep " + scene.string() + " --set cloth.sheet.dt=0.001,0.05,0.002 --out " +
                  out.string() + " --runner slurm --dry-run")
            .status,
        0);
    // Nothing ran yet: all missing.
    ASSERT_EQ(runTomato("sweep collect " + out.string()).status, 0);
    auto results = nlohmann::json::parse(readFile(out / "results.json"));
    EXPECT_EQ(results["missing"].size(), 3u);
    EXPECT_EQ(results["rows"][0]["status"], "missing");
    // Run the first two by hand, as their tasks would; the third stays missing.
    for (const std::string id : {"0001", "0002"})
        runTomato("run " + (out / "variants" / (id + ".tomato")).string() + " --resume " +
                  (out / "runs" / id).string() + " --confine " + out.string() + " --quiet");
    const Result c = runTomato("sweep collect " + out.string());
    ASSERT_EQ(c.status, 0) << c.output;
    results = nlohmann::json::parse(readFile(out / "results.json"));
    EXPECT_EQ(results["complete"], 1);
    EXPECT_EQ(results["failed"], nlohmann::json::array({"0002"}));
    EXPECT_EQ(results["missing"], nlohmann::json::array({"0003"}));
    EXPECT_EQ(results["rows"][1]["status"], "unstable");
    EXPECT_NE(results["rows"][1]["reason"].get<std::string>().find("cloth \"sheet\""),
              std::string::npos);
    EXPECT_NE(c.output.find("0003 missing"), std::string::npos) << c.output;
    // A task that failed before writing a report (its log says why) is failed, not missing.
    writeFile(out / "runs" / "0003" / "log.txt", "error: something the task said\n");
    ASSERT_EQ(runTomato("sweep collect " + out.string()).status, 0);
    results = nlohmann::json::parse(readFile(out / "results.json"));
    EXPECT_EQ(results["rows"][2]["status"], "failed");
    EXPECT_EQ(results["rows"][2]["reason"], "error: something the task said");
    // Not a sweep folder.
    EXPECT_EQ(runTomato("sweep collect " + dir_.string()).status, 2);
}

TEST_F(Sweep, SlurmDryRunWritesAJobArrayOfOneTaskPerVariant) {
    const fs::path scene = dir_ / "kinds.tomato";
    writeFile(scene, kScene);
    const fs::path out = dir_ / "sweep";
    ASSERT_EQ(
        runTomato("sweep " + scene.string() + " --set fps=10,20,30 --set duration=0.1,0.2 --out " +
                  out.string() + " --runner slurm --dry-run --time 00:10:00 --mem 1G --threads 2")
            .status,
        0);
    const std::string script = readFile(out / "sweep.sbatch");
    for (const char* line :
         {"#SBATCH --array=1-6\n", "#SBATCH --time=00:10:00\n", "#SBATCH --mem=1G\n",
          "#SBATCH --cpus-per-task=2\n", "#SBATCH --requeue\n", " --resume ", " --confine ",
          " --checkpoint-every 10"})
        EXPECT_NE(script.find(line), std::string::npos) << line << "\n" << script;
    EXPECT_FALSE(fs::exists(out / "runs" / "0001" / "report.json"));  // nothing submitted
    // The script's task for index 4 runs the right variant: execute it as Slurm would.
    const Result r = runTomato("--version");  // the binary the script names
    ASSERT_EQ(r.status, 0);
    const int rc = std::system(
        ("SLURM_ARRAY_TASK_ID=4 SLURM_CPUS_PER_TASK=1 bash " + (out / "sweep.sbatch").string())
            .c_str());
    EXPECT_EQ(rc, 0);
    const auto report = nlohmann::json::parse(readFile(out / "runs" / "0004" / "report.json"));
    EXPECT_EQ(report["frames"].size(), 4u);  // fps 20, duration 0.2
}

TEST_F(Sweep, ParallelRunnerHandsTheTasksToGnuParallel) {
    if (std::system("parallel --version >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "GNU parallel is not installed (Debian package `parallel`; "
                        "scripts/install-deps.sh installs it)";
    const fs::path scene = dir_ / "kinds.tomato";
    writeFile(scene, kScene);
    const fs::path out = dir_ / "sweep";
    const Result r = runTomato("sweep " + scene.string() + " --set cloth.sheet.bend=1,2,3 --out " +
                               out.string() + " --runner parallel --jobs 2");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string jobs = readFile(out / "sweep.jobs");
    EXPECT_EQ(std::count(jobs.begin(), jobs.end(), '\n'), 3);
    ASSERT_EQ(runTomato("sweep collect " + out.string()).status, 0);
    const auto results = nlohmann::json::parse(readFile(out / "results.json"));
    EXPECT_EQ(results["complete"], 3);
}

TEST_F(Sweep, BadInputWritesNothing) {
    const fs::path scene = dir_ / "kinds.tomato";
    writeFile(scene, kScene);
    const fs::path out = dir_ / "sweep";
    Result r =
        runTomato("sweep " + scene.string() + " --set cloth.sheet.mass=1,-1 --out " + out.string());
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("--set cloth.sheet.mass"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    r = runTomato("sweep " + scene.string() + " --set nothing.here=1 --out " + out.string());
    EXPECT_EQ(r.status, 2);
    EXPECT_FALSE(fs::exists(out));
}
