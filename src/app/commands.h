#pragma once
// The subcommands of the `tomato` tool (docs/user-guide.md "Commands"), callable
// in process by tests. Each returns the process exit status: 0 ok, 1 internal or I/O
// failure, 2 bad input (nothing written), 3 the simulation went unstable.
#include <iosfwd>
#include <optional>
#include <string>

namespace tomato::app {

enum ExitStatus { kOk = 0, kFailure = 1, kBadInput = 2, kUnstable = 3 };

// `tomato check SCENE`: parse and validate; prints a summary, or every error.
int checkScene(const std::string& scene_path, std::ostream& out, std::ostream& err);

struct RunOptions {
    std::string scene;
    std::string out_dir;
    std::optional<int> frames;   // stop after this many frames
    std::optional<int> threads;  // OpenMP threads; default: all cores
    bool rib = false;            // also write frame_<frame>.rib, as `output { rib }` does
    bool rib_caustics = false;   // the RIB files in two passes, photons then beauty (implies rib)
    bool quiet = false;
    bool progress = false;    // a live progress line (only on a terminal)
    bool png = false;         // --png: PNG frames even when the scene's output omits png
    std::string gl = "auto";  // --gl auto|egl|osmesa: the off-screen OpenGL backend
};

// `tomato run SCENE --out DIR`: simulate and write per-frame files and report.json.
int runScene(const RunOptions& options, std::ostream& out, std::ostream& err);

struct CcdOptions {
    std::string file;   // queries, one per line: 24 numbers (point, a, b, c at t = 0, then t = 1)
    bool json = false;  // print only the summary {"queries", "hits", "seconds"}
    double eps = 1e-6;  // the triangle's enlargement (thesis eq. 6.11), relative to its size
};

// `tomato ccd FILE [--json]`: the vertex-face CCD on every query of FILE, one result line
// per query ("1 TOI" or "0"). A bad line is an error naming FILE:line; nothing is printed.
int ccdCommand(const CcdOptions& options, std::ostream& out, std::ostream& err);

// Builds the CLI11 application and runs it on argv.
int runCommandLine(int argc, char** argv);

}  // namespace tomato::app
