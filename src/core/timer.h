#pragma once
// Wall-clock timing of pipeline stages: report.json lists, per stage that ran, the
// seconds it took (docs/architecture.md "The pipeline").
#include <chrono>
#include <string>
#include <vector>

namespace tomato {

class Stopwatch {
  public:
    Stopwatch() : start_(Clock::now()) {}
    void restart() { start_ = Clock::now(); }
    double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point start_;
};

// Accumulated seconds per named stage, in the order stages first ran.
class StageTimes {
  public:
    struct Entry {
        std::string name;
        double seconds = 0;
    };
    // Returns a slot to accumulate into; stable across calls (indices, not pointers,
    // are kept so the vector may grow during warm-up).
    std::size_t slot(const std::string& name);
    void add(std::size_t slot, double seconds) { entries_[slot].seconds += seconds; }
    const std::vector<Entry>& entries() const { return entries_; }
    bool has(const std::string& name) const;

  private:
    std::vector<Entry> entries_;
};

// Times one scope into a StageTimes slot.
class ScopedStage {
  public:
    ScopedStage(StageTimes& times, std::size_t slot) : times_(times), slot_(slot) {}
    ~ScopedStage() { times_.add(slot_, watch_.seconds()); }
    ScopedStage(const ScopedStage&) = delete;
    ScopedStage& operator=(const ScopedStage&) = delete;

  private:
    StageTimes& times_;
    std::size_t slot_;
    Stopwatch watch_;
};

}  // namespace tomato
