#pragma once
// `tomato bench contact --json`: contact (thesis ch. 6). The "ccd" rows time the
// vertex-face CCD (src/contact/ccd.h), one thread, on a random query set and on a
// near-contact set where almost every query touches or grazes the triangle, against
// the plain floating-point test of the thesis (harness/plain_cubic_ccd.h) on the same
// queries in the same run. Flags: bench/README.md; results: docs/benchmarks.md
// "## Contact: CCD".
//
// JSON (names are a contract):
//   {"threads": 1,
//    "ccd": [{"set": "random" | "near_contact", "queries", "ns_per_query", "hits",
//             "must_hit", "false_negatives",
//             "baseline": {"name": "plain_cubic", "ns_per_query", "hits", "false_negatives"},
//             "ratio_to_baseline"}]}
// must_hit: the queries built to cross the triangle's interior, well inside (a cheap
// reference); false_negatives: those of them reported as misses (0 for the CCD).
// ns_per_query: the best of 3 passes over the whole set, in CPU time of the thread.
#include <nlohmann/json.hpp>

#include "harness/bench_progress.h"

namespace tomato::bench {

struct BenchContactOptions {
    bool quick = false;      // 2e4 queries a set: for tests
    long queries = 1000000;  // per set
    ProgressHook progress;
};

nlohmann::json benchContact(const BenchContactOptions& options);

}  // namespace tomato::bench
