#pragma once
// How a benchmark tells its caller what it is running: the harness calls the hook before
// each case with the case's label and the number of cases in the whole run, so a caller
// can show "3/8 dfsph 1e4" and estimate the time left. The harness prints nothing itself
// (its only output is the JSON it returns); `tomato bench` turns the calls into a
// progress line on a terminal (src/app/progress.h).
#include <functional>
#include <string>

namespace tomato::bench {

// label: what runs next; total: the cases of this run, the same on every call.
using ProgressHook = std::function<void(const std::string& label, int total)>;

// A count for a label: "1e4" for a power of ten, else the number ("1500").
inline std::string countLabel(long n) {
    int e = 0;
    long p = n;
    while (p >= 10 && p % 10 == 0) p /= 10, ++e;
    return p == 1 && e > 0 ? "1e" + std::to_string(e) : std::to_string(n);
}

}  // namespace tomato::bench
