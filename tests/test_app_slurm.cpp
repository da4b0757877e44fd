// A real Slurm: the test starts a one-node cluster on localhost (Debian's slurm-wlm and
// munge; tests/slurm/one_node_cluster.sh writes its configuration into a temporary
// folder), submits a sweep of 8 variants as a job array with `tomato sweep --runner
// slurm`, waits for it, collects it and checks all 8 rows. Skipped, saying why, only
// where Slurm is not installed or cannot start here (not root, no munged).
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
    fs::path cluster_;
    std::string script_, job_;
    bool started_ = false;
};

}  // namespace

TEST_F(Slurm, ASweepOfEightVariantsRunsAsAJobArray) {
    const fs::path scene = dir_ / "sheet.tomato";
    writeFile(scene, kScene);
    const fs::path out = dir_ / "sweep";
    const Result r =
        runTomato("sweep " + scene.string() +
                  " --set cloth.sheet.stretch=300,400,500,600 --set cloth.sheet.bend=2,4"
                  " --out " +
                  out.string() + " --runner slurm --time 00:05:00 --mem 100M --checkpoint-every 1");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto manifest = nlohmann::json::parse(readFile(out / "sweep.json"));
    ASSERT_TRUE(manifest.contains("slurm_job")) << manifest.dump(2);
    job_ = manifest["slurm_job"].get<std::string>();

    // Wait for the array to leave the queue (3 minutes at most: a hung cluster fails the
    // test rather than hanging CI).
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(3);
    std::string queue;
    for (;;) {
        int status = 0;
        queue = shell("squeue -h -j " + job_ + " -o '%i %T %R'", &status);
        if (status == 0 && queue.find_first_not_of(" \n") == std::string::npos) break;
        ASSERT_LT(std::chrono::steady_clock::now(), deadline)
            << "the job array did not finish in 3 minutes; squeue says:\n"
            << queue << "\nslurmctld log:\n"
            << shell("tail -20 " + (cluster_ / "slurmctld.log").string());
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }

    const Result c = runTomato("sweep collect " + out.string());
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
        ASSERT_EQ(runTomato("run " + (out / "variants" / (std::string(id) + ".tomato")).string() +
                            " --out " + (dir_ / "here" / id).string() + " --threads 1 --quiet")
                      .status,
                  0);
        EXPECT_EQ(readFile(out / "runs" / id / "cloth_sheet_0003.obj"),
                  readFile(dir_ / "here" / id / "cloth_sheet_0003.obj"))
            << id;
    }
    EXPECT_NE(readFile(out / "runs" / "0001" / "cloth_sheet_0003.obj"),
              readFile(out / "runs" / "0006" / "cloth_sheet_0003.obj"));
}
