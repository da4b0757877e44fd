// The progress line of long commands (app/progress.h) and `tomato bench`'s use of it: a
// line on a terminal, nothing otherwise, and the JSON on stdout either way.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/bench_command.h"
#include "app/progress.h"

using tomato::app::Progress;

TEST(Progress, DisabledWritesNothing) {
    std::ostringstream out;
    {
        Progress p(out, false, "bench sph", 3);
        p.advance("sph 1e4");
        p.advance("dfsph 1e4");
        p.finish();
        p.advance("after finish");
    }
    EXPECT_TRUE(out.str().empty()) << out.str();
}

TEST(Progress, EnabledShowsTheCountAndWhatRuns) {
    std::ostringstream out;
    Progress p(out, true, "bench sph", 3);
    p.advance("sph 1e4");
    EXPECT_EQ(out.str(), "\rbench sph: 1/3 sph 1e4");  // no estimate before an item is done
    p.advance("dfsph 1e4, 2 threads");
    EXPECT_NE(out.str().find("\rbench sph: 2/3 dfsph 1e4, 2 threads"), std::string::npos)
        << out.str();
    EXPECT_NE(out.str().find(" s left"), std::string::npos) << out.str();
    p.advance("x");
    // A shorter line blanks what is left of the longer one before it.
    const std::string s = out.str();
    const std::string last = s.substr(s.rfind('\r'));
    EXPECT_EQ(last.rfind("\rbench sph: 3/3 x", 0), 0u) << last;
    EXPECT_GE(last.size(), std::string("\rbench sph: 2/3 dfsph 1e4, 2 threads").size());
    const std::string drawn = last.substr(0, last.find_last_not_of(' ') + 1);
    EXPECT_NE(drawn.find(" s left"), std::string::npos) << last;
    EXPECT_GT(last.size(), drawn.size()) << "no blanks after a shorter line: " << last;
    p.finish();
    EXPECT_NE(out.str().find("bench sph: 3/3 done in "), std::string::npos) << out.str();
    EXPECT_EQ(out.str().back(), '\n');
}

TEST(Progress, AnUnfinishedLineIsEndedOnDestruction) {
    std::ostringstream out;
    {
        Progress p(out, true, "bench cloth", 4);
        p.advance("fig. 4.12 step time 8^2");
    }
    EXPECT_EQ(out.str().back(), '\n');
}

TEST(Progress, FormatsDurations) {
    EXPECT_EQ(tomato::app::formatDuration(42.4), "42 s");
    EXPECT_EQ(tomato::app::formatDuration(420), "7 min");
    EXPECT_EQ(tomato::app::formatDuration(3900), "1 h 05 min");
}

// In process: the same JSON with and without the line; the line counts every case of
// the quick hash run (2 scenes x 8 structures + 1 scale size x 4 structures).
TEST(BenchCommand, ProgressOnlyWhenAsked) {
    tomato::app::BenchCommand c;
    c.what = "hash";
    c.hash.quick = true;
    std::ostringstream out, err;
    ASSERT_EQ(tomato::app::runBench(c, out, err, false), 0) << err.str();
    EXPECT_TRUE(err.str().empty()) << err.str();
    EXPECT_EQ(nlohmann::json::parse(out.str()).at("scale").size(), 4u);

    std::ostringstream out2, err2;
    ASSERT_EQ(tomato::app::runBench(c, out2, err2, true), 0) << err2.str();
    EXPECT_NE(err2.str().find("bench hash: 1/20 cloth uniform 2^-3"), std::string::npos)
        << err2.str();
    EXPECT_NE(err2.str().find("bench hash: 20/20 scale 2000 nanoflann"), std::string::npos)
        << err2.str();
    EXPECT_NE(err2.str().find("bench hash: 20/20 done in "), std::string::npos) << err2.str();
    EXPECT_EQ(nlohmann::json::parse(out2.str()).at("scale").size(), 4u);

    c.hash.structures = {"octree"};  // bad input: status 2, a message, no JSON
    std::ostringstream out3, err3;
    EXPECT_EQ(tomato::app::runBench(c, out3, err3, true), 2);
    EXPECT_TRUE(out3.str().empty());
    EXPECT_NE(err3.str().find("unknown structure 'octree'"), std::string::npos) << err3.str();
}

#ifdef TOMATO_BINARY
// Through the binary, stderr redirected to a file (not a terminal): no progress line;
// the subcommand's flags reach the harness (comma lists accepted as well as spaces).
TEST(BenchCommand, TheToolPrintsNoProgressWhenStderrIsNotATerminal) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / "tomato_test_bench_progress";
    fs::create_directories(dir);
    const std::string cmd =
        std::string(TOMATO_BINARY) +
        " bench hash --quick --no-scenes --structures uniform,cell_list --sizes 800 >" +
        (dir / "out.json").string() + " 2>" + (dir / "err.txt").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream err(dir / "err.txt");
    std::stringstream e;
    e << err.rdbuf();
    EXPECT_TRUE(e.str().empty()) << e.str();
    std::ifstream in(dir / "out.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_TRUE(j.at("scenes").empty());
    ASSERT_EQ(j.at("scale").size(), 2u);
    EXPECT_EQ(j.at("scale")[0].at("structure"), "uniform");
    EXPECT_EQ(j.at("scale")[1].at("n").get<long>(), 800);
    // A flag of another benchmark is a usage error (2), not silently ignored.
    EXPECT_EQ(std::system(
                  (std::string(TOMATO_BINARY) + " bench hash --quick --solvers sph >/dev/null 2>&1")
                      .c_str()) >>
                  8,
              2);
    fs::remove_all(dir);
}
#endif
