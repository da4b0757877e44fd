// A real Slurm: the test starts a one-node cluster on localhost (Debian's slurm-wlm and
// munge; tests/slurm/one_node_cluster.sh writes its configuration into a temporary
// folder), submits a sweep of 8 variants as a job array with `tomato sweep --runner
// slurm` into a folder with a space in its path, waits for it, collects it and checks
// all 8 rows; then a study (`tomato study --runner slurm`: a job array and a collect job
// after it) whose results must agree with the in-process study. Skipped, saying why,
// only where Slurm is not installed or cannot start here (not root, no munged).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <thread>

#include "app_process.h"

using namespace tomato_test;

namespace {

std::string shell(const std::string& cmd, int* status = nullptr) {
    std::string out;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (!p) return out;
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int raw = pclose(p);
    if (status) *status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return out;
}

const char* kScene = R"(scene "slurm_sheet" {
  duration 0.3  fps 10  gravity 0 -9.81 0
  cloth "sheet" {
    grid 6 6 size 0.5 0.5 center 0 1 0
    mass 0.1 stretch 500 shear 50 bend 5 damping projected 0.01
    pin 0 5
    integrator symplectic_euler dt 0.001
  }
}
)";

class Slurm : public TempDirTest {
  protected:
    void SetUp() override {
        TempDirTest::SetUp();
        cluster_ = dir_ / "cluster";
        script_ = source("tests/slurm/one_node_cluster.sh");
        int status = 0;
        const std::string out =
            shell("timeout 120 " + script_ + " start " + cluster_.string(), &status);
        if (status == 77) {
            started_ = false;
            GTEST_SKIP() << "no Slurm cluster on this machine: " << out;
        }
        started_ = true;
        ASSERT_EQ(status, 0) << "the one-node cluster did not start:\n" << out;
        setenv("SLURM_CONF", (cluster_ / "slurm.conf").string().c_str(), 1);
    }
    void TearDown() override {
        if (started_) {
            if (!job_.empty()) shell("timeout 20 scancel " + job_);
            shell("timeout 60 " + script_ + " stop " + cluster_.string());
            unsetenv("SLURM_CONF");
        }
        TempDirTest::TearDown();
    }
    // Waits until none of `jobs` (comma-separated) is in the queue; false after `limit`.
    bool waitForQueue(const std::string& jobs, std::chrono::seconds limit, std::string& queue) {
        const auto deadline = std::chrono::steady_clock::now() + limit;
        for (;;) {
            int status = 0;
            queue = shell("squeue -h -j " + jobs + " -o '%i %T %R'", &status);
            if (status == 0 && queue.find_first_not_of(" \n") == std::string::npos) return true;
            if (std::chrono::steady_clock::now() > deadline) return false;
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
        }
    }
    fs::path cluster_;
    std::string script_, job_;
    bool started_ = false;
};

}  // namespace

TEST_F(Slurm, ASweepOfEightVariantsRunsAsAJobArray) {
    const fs::path scene = dir_ / "sheet.tomato";
    writeFile(scene, kScene);
    // A space in the folder: sbatch must read the quoted #SBATCH --output.
    const fs::path out = dir_ / "slurm sweep";
    const Result r = runTomato(
        "sweep " + scene.string() +
        " --set cloth.sheet.stretch=300,400,500,600 --set cloth.sheet.bend=2,4"
        " --out '" +
        out.string() + "' --runner slurm --time 00:05:00 --mem 100M --checkpoint-every 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto manifest = nlohmann::json::parse(readFile(out / "sweep.json"));
    ASSERT_TRUE(manifest.contains("slurm_job")) << manifest.dump(2);
    job_ = manifest["slurm_job"].get<std::string>();

    // Wait for the array to leave the queue (3 minutes at most: a hung cluster fails the
    // test rather than hanging CI).
    std::string queue;
    ASSERT_TRUE(waitForQueue(job_, std::chrono::minutes(3), queue))
        << "the job array did not finish in 3 minutes; squeue says:\n"
        << queue << "\nslurmctld log:\n"
        << shell("tail -20 " + (cluster_ / "slurmctld.log").string());
    // Slurm wrote each task's own output where the quoted #SBATCH --output says.
    for (int k = 1; k <= 8; ++k)
        EXPECT_TRUE(fs::exists(out / "runs" / ("slurm-" + job_ + "_" + std::to_string(k) + ".out")))
            << k;

    const Result c = runTomato("sweep collect '" + out.string() + "'");
    ASSERT_EQ(c.status, 0) << c.output;
    const auto results = nlohmann::json::parse(readFile(out / "results.json"));
    ASSERT_EQ(results["rows"].size(), 8u);
    EXPECT_EQ(results["complete"], 8)
        << c.output << shell("cat " + (out / "runs").string() + "/*/log.txt");
    for (std::size_t k = 0; k < 8; ++k) {
        const auto& row = results["rows"][k];
        EXPECT_EQ(row["status"], "ok") << row.dump();
        EXPECT_EQ(row["parameters"]["cloth.sheet.stretch"], std::to_string(300 + 100 * (k / 2)));
        EXPECT_EQ(row["parameters"]["cloth.sheet.bend"], k % 2 ? "4" : "2");
        EXPECT_GT(row["steps"].get<long long>(), 0);
    }
    // Each task ran its own variant: its last frame is that variant's, run here.
    for (const char* id : {"0001", "0006"}) {
        ASSERT_EQ(runTomato("run '" + (out / "variants" / (std::string(id) + ".tomato")).string() +
                            "' --out " + (dir_ / "here" / id).string() + " --threads 1 --quiet")
                      .status,
                  0);
        EXPECT_EQ(readFile(out / "runs" / id / "cloth_sheet_0003.obj"),
                  readFile(dir_ / "here" / id / "cloth_sheet_0003.obj"))
            << id;
    }
    EXPECT_NE(readFile(out / "runs" / "0001" / "cloth_sheet_0003.obj"),
              readFile(out / "runs" / "0006" / "cloth_sheet_0003.obj"));
}

// A study's ladder on the cluster: 20 ladder runs and the reference's first candidate as
// a job array, the analysis as a job that waits for it (afterany: unstable runs exit 3).
// Its results.json must give the in-process study's numbers.
TEST_F(Slurm, AStudyRunsAsAJobArrayAndACollectJob) {
    const std::string scene = source("tests/data/scenes/small_sheet.tomato");
    const std::string flags = " --duration 0.05 --ladder -1 0";
    const fs::path out = dir_ / "slurm study";
    const Result r = runTomato("study " + scene + flags + " --out '" + out.string() +
                               "' --runner slurm --time 00:05:00 --mem 100M");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto manifest = nlohmann::json::parse(readFile(out / "study.json"));
    ASSERT_TRUE(manifest.contains("slurm_job")) << manifest.dump(2);
    ASSERT_TRUE(manifest.contains("slurm_collect_job")) << manifest.dump(2);
    job_ = manifest["slurm_job"].get<std::string>() + "," +
           manifest["slurm_collect_job"].get<std::string>();
    std::string queue;
    ASSERT_TRUE(waitForQueue(job_, std::chrono::minutes(3), queue))
        << "the study did not finish in 3 minutes; squeue says:\n"
        << queue;
    ASSERT_TRUE(fs::exists(out / "results.json"))
        << shell("cat '" + out.string() + "'/runs/slurm-study-collect-*.out");
    const auto got = nlohmann::json::parse(readFile(out / "results.json"));
    const Result here = runTomato("study " + scene + flags + " --jobs 2 --json");
    ASSERT_EQ(here.status, 0) << here.output;
    const auto expected = nlohmann::json::parse(here.output);
    EXPECT_EQ(got["reference"]["dt"], expected["reference"]["dt"]);
    ASSERT_EQ(got["runs"].size(), 20u);
    ASSERT_EQ(got["runs"].size(), expected["runs"].size());
    const double round_off = expected["round_off"].get<double>();
    for (std::size_t i = 0; i < got["runs"].size(); ++i) {
        const auto &x = expected["runs"][i], &y = got["runs"][i];
        for (const char* k : {"integrator", "lambda", "dt", "stable"})
            EXPECT_EQ(x[k], y[k]) << i << " " << k;
        if (x["error"].is_number() && y["error"].is_number()) {
            EXPECT_NEAR(x["error"].get<double>(), y["error"].get<double>(),
                        std::max(1e-9 * x["error"].get<double>(), round_off))
                << i;
        } else {
            EXPECT_EQ(x["error"].is_null(), y["error"].is_null()) << i;
        }
    }
}
