// `tomato study --runner`: the study's runs as tasks of a sweep folder, run by the local
// runner and by GNU parallel, and the analysis read back from their outputs must give
// the in-process study's numbers to round-off (same runs, same steps, final states read
// bit for bit from the checkpoints). Also: collect on a partial study, the Slurm dry run
// (a job array and a collect job), and a folder with spaces in its path.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/study.h"
#include "app/study_runner.h"
#include "app/sweep_command.h"
#include "app_process.h"

using namespace tomato;
using namespace tomato_test;

namespace {

app::StudyCommandOptions smallStudy() {
    app::StudyCommandOptions o;
    o.scene = source("tests/data/scenes/small_sheet.tomato");
    o.study.duration = 0.05;
    o.study.ladder_low = -2;
    o.study.ladder_high = 0;
    o.study.jobs = 2;
    return o;
}

nlohmann::json inProcess() {
    std::ostringstream out, err;
    EXPECT_EQ(app::studyScene(smallStudy(), out, err), 0) << err.str();
    return nlohmann::json::parse(out.str());
}

nlohmann::json withRunner(const std::string& runner, const fs::path& dir,
                          std::string* log = nullptr) {
    app::SweepOptions r;
    r.runner = runner;
    r.out_dir = dir.string();
    r.jobs = 2;
    r.tomato = TOMATO_BINARY;
    std::ostringstream out, err;
    const int rc = app::studyWithRunner(smallStudy(), r, out, err);
    if (log) *log = err.str();
    EXPECT_EQ(rc, 0) << err.str();
    if (rc != 0) return {};
    return nlohmann::json::parse(out.str());
}

// Equal to round-off: the same runs (integrator, lambda, dt exactly, stability), errors
// within 1e-9 relative or the study's round-off, the same reference and fitted curves.
void expectSameStudy(const nlohmann::json& a, const nlohmann::json& b) {
    ASSERT_FALSE(b.is_null());
    EXPECT_EQ(a["dt_anchor"], b["dt_anchor"]);
    EXPECT_EQ(a["duration"], b["duration"]);
    EXPECT_EQ(a["reference"]["dt"], b["reference"]["dt"]);
    EXPECT_EQ(a["reference"]["integrator"], b["reference"]["integrator"]);
    const double round_off = a["round_off"].get<double>();
    EXPECT_NEAR(a["round_off"].get<double>(), b["round_off"].get<double>(), 1e-9 * round_off);
    ASSERT_EQ(a["runs"].size(), b["runs"].size());
    for (std::size_t i = 0; i < a["runs"].size(); ++i) {
        const auto &x = a["runs"][i], &y = b["runs"][i];
        for (const char* k : {"integrator", "lambda", "dt", "stable", "tolerance"})
            EXPECT_EQ(x[k], y[k]) << i << " " << k;
        if (x["error"].is_null() || y["error"].is_null()) {
            EXPECT_EQ(x["error"].is_null(), y["error"].is_null()) << i;
            continue;
        }
        const double ex = x["error"].get<double>(), ey = y["error"].get<double>();
        EXPECT_NEAR(ex, ey, std::max(1e-9 * std::abs(ex), round_off))
            << i << " " << x["integrator"] << " dt " << x["dt"];
    }
    ASSERT_EQ(a["curves"].size(), b["curves"].size());
    for (std::size_t i = 0; i < a["curves"].size(); ++i) {
        const auto &x = a["curves"][i], &y = b["curves"][i];
        for (const char* k : {"integrator", "lambda", "fitted_points", "monotone", "reason"})
            EXPECT_EQ(x[k], y[k]) << i << " " << k;
        if (x["slope"].is_number() && y["slope"].is_number()) {
            EXPECT_NEAR(x["slope"].get<double>(), y["slope"].get<double>(), 1e-6) << i;
        } else {
            EXPECT_EQ(x["slope"].is_null(), y["slope"].is_null()) << i;
        }
    }
}

class StudyRunner : public TempDirTest {};

}  // namespace

TEST_F(StudyRunner, LocalRunnerAgreesWithTheInProcessStudy) {
    const nlohmann::json expected = inProcess();
    const fs::path out = dir_ / "study";
    const nlohmann::json got = withRunner("local", out);
    expectSameStudy(expected, got);
    // 30 ladder runs and the reference's first candidate, each a variant and a run folder
    // with its report and final checkpoint; the printed JSON is also results.json.
    const auto manifest = nlohmann::json::parse(readFile(out / "study.json"));
    EXPECT_EQ(manifest["ladder_runs"], 30);
    ASSERT_GE(manifest["variants"].size(), 31u);
    EXPECT_EQ(manifest["variants"][30]["role"], "reference");
    for (const char* id : {"0001", "0031"}) {
        EXPECT_TRUE(fs::exists(out / "variants" / (std::string(id) + ".tomato"))) << id;
        EXPECT_TRUE(fs::exists(out / "runs" / id / "report.json")) << id;
    }
    EXPECT_TRUE(fs::exists(out / "runs" / "0001" / "checkpoint.bin"));
    EXPECT_EQ(nlohmann::json::parse(readFile(out / "results.json")), got);
    // Each variant is a scene `tomato check` accepts.
    EXPECT_EQ(runTomato("check " + (out / "variants" / "0031.tomato").string()).status, 0);
    // Collecting again reads the same runs: the same numbers.
    std::ostringstream again, err;
    app::StudyCollectOptions c;
    c.dir = out.string();
    ASSERT_EQ(app::studyCollect(c, again, err), 0) << err.str();
    expectSameStudy(expected, nlohmann::json::parse(again.str()));
    // --plot draws the log-log PNG from the collected study, as `tomato study --plot` does.
    if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
        const fs::path png = dir_ / "study plot.png";
        const Result p =
            runTomato("study collect " + out.string() + " --plot '" + png.string() + "'");
        ASSERT_EQ(p.status, 0) << p.output;
        EXPECT_EQ(readFile(png).substr(1, 3), "PNG");
        EXPECT_FALSE(fs::exists(png.string() + ".json"));  // the plot's input is removed
    } else {
        std::cout << "python3-matplotlib is not installed: --plot is not checked\n";
    }
}

TEST_F(StudyRunner, ParallelRunnerInAFolderWithSpacesAgreesToo) {
    if (std::system("parallel --version >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "GNU parallel is not installed (Debian package `parallel`; "
                        "scripts/install-deps.sh installs it)";
    const fs::path out = dir_ / "a study's folder" / "with spaces";
    std::string log;
    const nlohmann::json got = withRunner("parallel", out, &log);
    expectSameStudy(inProcess(), got);
    const std::string jobs = readFile(out / "study.jobs");
    EXPECT_NE(jobs.find("'\\''s folder/with spaces/variants/0001.tomato'"), std::string::npos)
        << jobs;
    EXPECT_TRUE(fs::exists(out / "study.joblog"));
}

TEST_F(StudyRunner, CollectListsRunsNotDoneAndAnalysesNothing) {
    const fs::path out = dir_ / "study";
    app::SweepOptions r;
    r.runner = "local";
    r.dry_run = true;
    r.out_dir = out.string();
    std::ostringstream out_text, err;
    ASSERT_EQ(app::studyWithRunner(smallStudy(), r, out_text, err), 0) << err.str();
    EXPECT_EQ(out_text.str(), "");
    // Two tasks run by hand, as a runner would; the rest stay missing, one failed.
    for (int i : {1, 2})
        ASSERT_EQ(runTomato("run " +
                            (out / "variants" / ("000" + std::to_string(i) + ".tomato")).string() +
                            " --resume " + (out / "runs" / ("000" + std::to_string(i))).string() +
                            " --checkpoint-every 1 --quiet")
                      .status,
                  0);
    writeFile(out / "runs" / "0003" / "log.txt", "error: the node went away\n");
    const Result c = runTomato("study collect " + out.string());
    EXPECT_EQ(c.status, 1) << c.output;
    EXPECT_NE(c.output.find("29 of 31 run(s) are not done"), std::string::npos) << c.output;
    EXPECT_NE(c.output.find("0003 failed: error: the node went away"), std::string::npos)
        << c.output;
    EXPECT_NE(c.output.find("0004 missing: no report.json"), std::string::npos) << c.output;
    EXPECT_EQ(c.output.find("0001 "), std::string::npos) << c.output;
    EXPECT_FALSE(fs::exists(out / "results.json"));
    // Not a study folder.
    EXPECT_EQ(runTomato("study collect " + dir_.string()).status, 2);
    // A second study into the same folder is refused.
    EXPECT_EQ(
        runTomato("study " + smallStudy().scene + " --runner local --out " + out.string()).status,
        2);
}

TEST_F(StudyRunner, SlurmDryRunWritesAJobArrayAndACollectJob) {
    const fs::path out = dir_ / "study 100%";
    const Result r = runTomato("study " + smallStudy().scene + " --duration 0.05 --ladder -2 0" +
                               " --runner slurm --dry-run --time 00:05:00 --mem 500M --out '" +
                               out.string() + "'");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string array = readFile(out / "study.sbatch");
    for (const std::string& line :
         {std::string("#SBATCH --array=1-31\n"), std::string("#SBATCH --time=00:05:00\n"),
          "#SBATCH --output=\"" + (dir_ / "study 100%%").string() + "/runs/slurm-%A_%a.out\"\n",
          std::string(" --checkpoint-every 1")})
        EXPECT_NE(array.find(line), std::string::npos) << line << "\n" << array;
    const std::string collect = readFile(out / "study-collect.sbatch");
    EXPECT_NE(collect.find(" study collect '" + out.string() + "'"), std::string::npos) << collect;
    EXPECT_NE(collect.find("#SBATCH --output=\"" + (dir_ / "study 100%%").string() +
                           "/runs/slurm-study-collect-%j.out\"\n"),
              std::string::npos)
        << collect;
    EXPECT_FALSE(fs::exists(out / "runs" / "0001" / "report.json"));  // nothing submitted
    // Task 31 (the reference candidate), run as Slurm would run it.
    ASSERT_EQ(std::system(("SLURM_ARRAY_TASK_ID=31 SLURM_CPUS_PER_TASK=1 bash '" +
                           (out / "study.sbatch").string() + "'")
                              .c_str()),
              0);
    const auto report = nlohmann::json::parse(readFile(out / "runs" / "0031" / "report.json"));
    EXPECT_EQ(report["status"], "ok");
    EXPECT_TRUE(fs::exists(out / "runs" / "0031" / "checkpoint.bin"));
    // A folder that no #SBATCH line can hold is refused before anything is written.
    const fs::path quote = dir_ / "a\"quote";
    const Result q = runTomato("study " + smallStudy().scene + " --runner slurm --dry-run --out '" +
                               quote.string() + "'");
    EXPECT_EQ(q.status, 2) << q.output;
    EXPECT_NE(q.output.find("double quote"), std::string::npos) << q.output;
    EXPECT_FALSE(fs::exists(quote));
}
