// Resumable runs (`tomato run --checkpoint-every N`, `--resume DIR`): a run killed with
// SIGKILL at random moments, several times, then resumed, writes every frame file
// byte-identical to an uninterrupted run's, and its report.json agrees (wall times
// aside); a run split into frame ranges continues exactly; a truncated, altered, foreign
// or unknown-version checkpoint is refused with a clear message (exit 2), never a crash.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "app_process.h"

using namespace tomato_test;

namespace {

// Everything with state between frames: an explicit cloth with the consistent filter
// (its measured modes), an implicit BDF2 cloth on CG (history, warm start), and a
// CFL-adaptive DFSPH fluid (warm start, reordering) in a tank.
const char* kScene = R"(scene "resume" {
  duration 1.0  fps 30  gravity 0 -9.81 0
  cloth "filtered" {
    grid 8 8 size 0.4 0.4 center -0.2 0.8 0
    mass 0.1 stretch 800 shear 80 bend 8 damping projected 0.01
    pin 0 7
    integrator symplectic_euler dt 0.002 filter 1
    on_instability halve_dt
  }
  cloth "implicit" {
    grid 6 6 size 0.3 0.3 center 0.25 0.8 0
    mass 0.1 stretch 2000 shear 200 bend 20 damping projected 0.02
    pin corners
    integrator bdf2 dt 0.01 solver cg tol 1e-8
  }
  fluid "water" {
    block min -0.1 0.02 -0.05 max 0.05 0.15 0.05 spacing 0.02
    block min 0.2 0.86 -0.04 max 0.3 0.92 0.04 spacing 0.02
    solver dfsph rest_density 1000 viscosity 0.01 radius 0.04 cfl 0.3 dt 0.005 reorder_interval 4
  }
  obstacle "tank" { box min -0.3 0 -0.15 max 0.4 1.2 0.15 inside }
  output { obj ply }
}
)";

// report.json without what depends on the wall clock.
// The checkpoint stage is left out too: the reference run writes none.
nlohmann::json withoutWallTimes(nlohmann::json j) {
    j.erase("wall_seconds");
    nlohmann::json stages = nlohmann::json::array();
    for (auto& s : j["stages"])
        if (s["name"] != "checkpoint") stages.push_back({{"name", s["name"]}});
    j["stages"] = stages;
    for (auto& f : j["frames"]) f.erase("wall_seconds"), f.erase("render_seconds");
    return j;
}

std::vector<std::string> frameFiles(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("cloth_", 0) == 0 || name.rfind("fluid_", 0) == 0) out.push_back(name);
    }
    std::sort(out.begin(), out.end());
    return out;
}

class Checkpoint : public TempDirTest {
  protected:
    void SetUp() override {
        TempDirTest::SetUp();
        scene_ = (dir_ / "resume.tomato").string();
        writeFile(scene_, kScene);
    }
    // The uninterrupted run, without checkpoints.
    void reference() {
        const Result r = runTomato("run " + scene_ + " --out " + (dir_ / "ref").string() +
                                   " --threads 2 --quiet");
        EXPECT_EQ(r.status, 0) << r.output;
        // The upper block lands on the implicit cloth: the impulses its boundary samples
        // receive from the liquid's pressure (docs/fluid.md "Moving samples"), carried
        // and low-pass filtered from one coupling step to the next, and those of any
        // contact, are part of what a checkpoint must keep (the frames compared below).
    }
    void expectSameAsReference(const fs::path& dir) {
        const auto ref = frameFiles(dir_ / "ref");
        ASSERT_EQ(ref.size(), 90u);  // 30 frames of 2 cloths (OBJ) and a fluid (PLY)
        EXPECT_EQ(frameFiles(dir), ref);
        for (const std::string& f : ref)
            EXPECT_EQ(readFile(dir / f), readFile(dir_ / "ref" / f)) << f << " differs";
        const auto a = nlohmann::json::parse(readFile(dir_ / "ref" / "report.json"));
        const auto b = nlohmann::json::parse(readFile(dir / "report.json"));
        EXPECT_EQ(withoutWallTimes(a), withoutWallTimes(b));
    }
    std::string scene_;
};

}  // namespace

// Frames of the first cloth written so far in `dir`.
int framesWritten(const fs::path& dir) {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        n += name.rfind("cloth_filtered_", 0) == 0 && e.path().extension() == ".obj";
    }
    return n;
}

TEST_F(Checkpoint, KilledAtRandomMomentsAndResumedWritesIdenticalFrames) {
    reference();
    const fs::path run = dir_ / "killed";
    std::random_device device;
    const unsigned seed = device();
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    // Each run is killed a random 1 to 5 frames past where its predecessor stopped, a
    // random 0 to 20 ms after that frame's file appeared: inside a frame, inside a file
    // write or inside a checkpoint write, whatever the machine's speed.
    std::uniform_int_distribution<int> frames_more(1, 5);
    std::uniform_int_distribution<int> delay_us(0, 20000);
    const std::vector<std::string> args = {
        "run", scene_,      "--resume", run.string(), "--checkpoint-every",
        "1",   "--threads", "2",        "--quiet"};
    int killed = 0;
    for (int k = 0; k < 5; ++k) {
        const int target = framesWritten(run) + frames_more(rng);
        const pid_t pid = startTomato(args);
        ASSERT_GT(pid, 0);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        int status = 0;
        bool exited = false;
        while (framesWritten(run) < target && std::chrono::steady_clock::now() < deadline) {
            if (waitpid(pid, &status, WNOHANG) == pid) {
                exited = true;
                break;
            }
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        if (!exited) {
            std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
        }
        killed += WIFSIGNALED(status);
    }
    EXPECT_GE(killed, 3) << "most runs should have been killed before they finished";
    // The last resume runs to the end.
    const pid_t pid = startTomato(args);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    expectSameAsReference(run);
}

TEST_F(Checkpoint, AFrameRangeRunContinuesExactly) {
    reference();
    const fs::path run = dir_ / "split";
    Result r = runTomato("run " + scene_ + " --out " + run.string() +
                         " --frames 13 --checkpoint-every 5 --threads 2 --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    // The second job needs nothing but the folder: the checkpoint names the scene.
    r = runTomato("run --resume " + run.string() + " --threads 2 --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    expectSameAsReference(run);
}

TEST_F(Checkpoint, DamagedForeignOrUnknownCheckpointsAreRefused) {
    const fs::path run = dir_ / "run";
    ASSERT_EQ(runTomato("run " + scene_ + " --out " + run.string() +
                        " --frames 3 --checkpoint-every 1 --quiet")
                  .status,
              0);
    const fs::path ck = run / "checkpoint.bin";
    const std::string good = readFile(ck);
    ASSERT_GT(good.size(), 40u);
    auto refused = [&](const std::string& bytes, const std::string& says) {
        writeFile(ck, bytes);
        const Result r = runTomato("run " + scene_ + " --resume " + run.string() + " --quiet");
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find("checkpoint " + ck.string()), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(says), std::string::npos) << r.output;
    };
    refused(good.substr(0, good.size() / 2), "truncated");
    refused(good.substr(0, 20), "truncated");
    std::string altered = good;
    altered[altered.size() / 2] ^= 0x10;
    refused(altered, "checksum");
    refused("root:x:0:0:root:/root:/bin/bash\n", "not a tomato checkpoint");
    std::string version = good;
    version[8] = 99;  // the version field, little-endian
    refused(version, "format version 99");
    // A checkpoint of another scene (the same with a stiffer cloth).
    std::string other = kScene;
    other.replace(other.find("stretch 800"), 11, "stretch 900");
    const fs::path other_scene = dir_ / "other.tomato";
    writeFile(other_scene, other);
    writeFile(ck, good);
    const Result r =
        runTomato("run " + other_scene.string() + " --resume " + run.string() + " --quiet");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("another scene"), std::string::npos) << r.output;
    // The good one still resumes.
    EXPECT_EQ(
        runTomato("run " + scene_ + " --resume " + run.string() + " --frames 4 --quiet").status, 0);
    // --resume without a checkpoint and without a scene says what to do.
    const Result none = runTomato("run --resume " + (dir_ / "empty").string());
    EXPECT_EQ(none.status, 2);
    EXPECT_NE(none.output.find("no checkpoint.bin"), std::string::npos) << none.output;
}
