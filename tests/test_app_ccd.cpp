// `tomato ccd FILE [--json]` through the real binary: one result line per query, the
// JSON summary, and bad lines refused with FILE:line and status 2, nothing printed.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Result {
    int status = -1;
    std::string out, err;
};

Result tomato(const std::string& args, const fs::path& dir) {
    const fs::path err_file = dir / "stderr.txt";
    const std::string cmd = std::string(TOMATO_BINARY) + " " + args + " 2>" + err_file.string();
    Result r;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int raw = pclose(p);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream in(err_file);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
}

class CcdCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("tomato_ccd_" +
                std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& text) {
        const fs::path p = dir_ / "queries.txt";
        std::ofstream(p) << text;
        return p.string();
    }
    fs::path dir_;
};

// A static triangle in z = 0 (corners (0,0,0), (1,0,0), (0,1,0)) and a point falling
// from z = start to z = end at (x, y).
std::string fall(double x, double y, double start, double end) {
    std::ostringstream s;
    s << x << ' ' << y << ' ' << start << "  0 0 0  1 0 0  0 1 0  " << x << ' ' << y << ' ' << end
      << "  0 0 0  1 0 0  0 1 0\n";
    return s.str();
}

TEST_F(CcdCommand, OneLinePerQuery) {
    const std::string file =
        write("# point, a, b, c at t = 0, then at t = 1\n" + fall(0.25, 0.25, 1, -1) +
              fall(2, 2, 1, -1) + "\n" + fall(0.2, 0.3, 1, 0.5) + fall(0.1, 0.1, 0.75, -0.25));
    const Result r = tomato("ccd " + file, dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    std::istringstream lines(r.out);
    std::vector<std::string> got;
    for (std::string l; std::getline(lines, l);) got.push_back(l);
    ASSERT_EQ(got.size(), 4u) << r.out;
    // The first crosses the plane inside the triangle at t = 0.5, the fourth at t = 0.75;
    // the time of impact is never later than the contact and within the resolution.
    double toi = 0;
    ASSERT_EQ(std::sscanf(got[0].c_str(), "1 %lf", &toi), 1) << got[0];
    EXPECT_LE(toi, 0.5);
    EXPECT_GT(toi, 0.5 - 1e-5);
    EXPECT_EQ(got[1], "0");
    EXPECT_EQ(got[2], "0");
    ASSERT_EQ(std::sscanf(got[3].c_str(), "1 %lf", &toi), 1) << got[3];
    EXPECT_LE(toi, 0.75);
    EXPECT_GT(toi, 0.75 - 1e-5);
}

TEST_F(CcdCommand, JsonSummary) {
    const std::string file =
        write(fall(0.25, 0.25, 1, -1) + fall(2, 2, 1, -1) + fall(0.5, 0.1, 1, -1));
    const Result r = tomato("ccd " + file + " --json", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("queries"), 3);
    EXPECT_EQ(j.at("hits"), 2);
    EXPECT_GE(j.at("seconds").get<double>(), 0.0);
}

TEST_F(CcdCommand, BadLinesNameFileAndLine) {
    const std::string file = write(fall(0.25, 0.25, 1, -1) + "1 2 3\n" + fall(2, 2, 1, -1) +
                                   "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 zero\n");
    const Result r = tomato("ccd " + file, dir_);
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(file + ":2:1: error: expected 24 numbers"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file + ":4:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("'zero'"), std::string::npos) << r.err;

    const Result missing = tomato("ccd " + (dir_ / "nope.txt").string(), dir_);
    EXPECT_EQ(missing.status, 2);
    EXPECT_TRUE(missing.out.empty());
    EXPECT_NE(missing.err.find("nope.txt"), std::string::npos) << missing.err;
}

}  // namespace
