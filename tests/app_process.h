#pragma once
// The `tomato` binary as a child process for the app tests (sweep, checkpoints,
// confinement, Slurm): run it and read its status and output, or start it in the
// background to kill it. Plus a temporary folder per test and file helpers.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tomato_test {

namespace fs = std::filesystem;

struct Result {
    int status = -1;
    std::string output;  // stdout and stderr together
};

// env: variable assignments put before the command ("NAME=value ..."), or none.
inline Result runTomato(const std::string& args, const std::string& env = "") {
    const std::string cmd = env + " " + std::string(TOMATO_BINARY) + " " + args + " 2>&1";
    Result r;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
    const int raw = pclose(p);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return r;
}

// Starts tomato with argv (no shell), output to /dev/null; returns its pid.
inline pid_t startTomato(const std::vector<std::string>& args) {
    const pid_t pid = fork();
    if (pid == 0) {
        FILE* null = std::fopen("/dev/null", "w");
        if (null) dup2(fileno(null), 1), dup2(fileno(null), 2);
        std::vector<char*> argv;
        std::string bin = TOMATO_BINARY;
        argv.push_back(bin.data());
        std::vector<std::string> copy = args;
        for (auto& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

inline std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

inline std::string source(const std::string& rel) {
    return std::string(TOMATO_SOURCE_DIR) + "/" + rel;
}

// A fresh folder under the temporary directory, named after the test, removed after it.
class TempDirTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / (std::string("tomato_") + info->test_suite_name() + "_" +
                                            info->name() + "_" + std::to_string(getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    fs::path dir_;
};

}  // namespace tomato_test
