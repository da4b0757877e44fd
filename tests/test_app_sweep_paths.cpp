// Sweep folders whose path holds spaces, quotes and '%': every path in the generated job
// files is quoted (the shell lines of parallel and the Slurm script) or, in #SBATCH
// lines, double-quoted with '%' doubled, and the tasks run. A path that no #SBATCH line
// can hold is refused before anything is written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app_process.h"

using namespace tomato_test;

namespace {

const char* kScene =
    "scene \"sheet\" {\n  duration 0.1  fps 20\n  cloth \"sheet\" {\n"
    "    grid 4 4 size 0.2 0.2 center 0 1 0  mass 0.05  stretch 200 shear 20 bend 2\n"
    "    pin 0 3\n    integrator symplectic_euler dt 0.001\n  }\n}\n";

class SweepPaths : public TempDirTest {
  protected:
    fs::path scene() {
        const fs::path s = dir_ / "sheet.tomato";
        writeFile(s, kScene);
        return s;
    }
    // Quoted for the test's own shell (runTomato goes through popen).
    static std::string q(const fs::path& p) {
        std::string s(1, '\'');
        s.append(p.string());
        s.push_back('\'');
        return s;
    }
};

}  // namespace

TEST_F(SweepPaths, SlurmScriptQuotesAFolderWithSpacesAndRunsFromIt) {
    const fs::path out = dir_ / "my sweeps" / "it's 50% done";
    const Result r =
        runTomato("sweep " + scene().string() +
                  " --set cloth.sheet.stretch=200,300 --runner slurm --dry-run --out " +
                  q(dir_ / "my sweeps" / "it'\\''s 50% done"));
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string script = readFile(out / "sweep.sbatch");
    const std::string pattern_dir = (dir_ / "my sweeps" / "it's 50%% done").string();
    EXPECT_NE(script.find("#SBATCH --output=\"" + pattern_dir + "/runs/slurm-%A_%a.out\"\n"),
              std::string::npos)
        << script;
    // Shell lines quote the folder: ' becomes '\''.
    EXPECT_NE(script.find("--confine '" + (dir_ / "my sweeps").string() + "/it'\\''s 50% done'"),
              std::string::npos)
        << script;
    // Run task 2 as Slurm would: it finds its variant and writes into its run folder.
    ASSERT_EQ(std::system(("SLURM_ARRAY_TASK_ID=2 bash " + q(dir_ / "my sweeps") +
                           "/\"it's 50% done/sweep.sbatch\"")
                              .c_str()),
              0);
    const auto report = nlohmann::json::parse(readFile(out / "runs" / "0002" / "report.json"));
    EXPECT_EQ(report["status"], "ok");
    EXPECT_EQ(report["frames"].size(), 2u);
}

TEST_F(SweepPaths, LocalAndParallelRunnersRunInAFolderWithSpaces) {
    for (const std::string runner : {"local", "parallel"}) {
        if (runner == "parallel" && std::system("parallel --version >/dev/null 2>&1") != 0) {
            std::cout << "GNU parallel is not installed: its case is skipped\n";
            continue;
        }
        const fs::path out = dir_ / ("sweep with " + runner + " runner");
        const Result r = runTomato("sweep " + scene().string() +
                                   " --set cloth.sheet.bend=1,2,3 --jobs 2 --runner " + runner +
                                   " --out " + q(out));
        ASSERT_EQ(r.status, 0) << runner << ": " << r.output;
        const Result c = runTomato("sweep collect " + q(out));
        ASSERT_EQ(c.status, 0) << c.output;
        const auto results = nlohmann::json::parse(readFile(out / "results.json"));
        EXPECT_EQ(results["complete"], 3) << runner << ": " << c.output;
        EXPECT_TRUE(fs::exists(out / "runs" / "0003" / "cloth_sheet_0002.obj")) << runner;
    }
}

TEST_F(SweepPaths, SlurmRefusesAFolderNoSbatchLineCanHold) {
    const fs::path out = dir_ / "back\\slash";
    const Result r =
        runTomato("sweep " + scene().string() +
                  " --set cloth.sheet.bend=1,2 --runner slurm --dry-run --out " + q(out));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("no #SBATCH line can hold"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
}
