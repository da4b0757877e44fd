#pragma once
// Independent runs of `study` and `stability` side by side (`--jobs N`). Each job runs
// with one OpenMP thread, whatever N is, so its numbers do not depend on how many jobs
// share the machine: a reduction inside a step sums in the same order for N = 1 and
// N = 16. Jobs write their results into slots of their own, so the caller collects
// them in job order, not in the order they finish.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tomato::app {

// The default of --jobs: every core.
inline int defaultJobs() { return std::max(1u, std::thread::hardware_concurrency()); }

// Runs job(0) .. job(count - 1) on up to `jobs` threads, jobs taken in index order (so
// put the longest first). done(i) is called, one call at a time, after job i finishes.
// If jobs throw, the exception of the lowest index is rethrown once all have stopped,
// so the error a user sees does not depend on N either.
inline void runJobs(int jobs, int count, const std::function<void(int)>& job,
                    const std::function<void(int)>& done = {}) {
    std::atomic<int> next{0};
    std::atomic<bool> failed{false};
    std::mutex done_mutex;
    std::vector<std::exception_ptr> errors(std::size_t(std::max(count, 0)));
    auto worker = [&] {
        omp_set_num_threads(1);
        while (!failed) {
            const int i = next++;
            if (i >= count) break;
            try {
                job(i);
            } catch (...) {
                errors[std::size_t(i)] = std::current_exception();
                failed = true;
                continue;
            }
            if (done) {
                std::lock_guard lock(done_mutex);
                done(i);
            }
        }
    };
    const int n = std::clamp(jobs, 1, std::max(count, 1));
    std::vector<std::thread> threads;
    threads.reserve(std::size_t(n));
    for (int t = 0; t < n; ++t) threads.emplace_back(worker);
    for (auto& t : threads) t.join();
    for (const auto& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace tomato::app
