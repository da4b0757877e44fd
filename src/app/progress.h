#pragma once
// A live progress line for long commands (`study`, `stability`): what runs, how many of
// the total are done, the last finished item, and the time left extrapolated from the
// mean time per item. Enabled only when the stream is a terminal, so scripts and tests
// that capture stderr see nothing. Safe to advance from several threads.
#include <chrono>
#include <mutex>
#include <ostream>
#include <string>

namespace tomato::app {

class Progress {
  public:
    Progress(std::ostream& out, bool enabled, std::string what, int total);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // One more item done; `label` says which.
    void advance(std::string label);
    // Ends the line (once; later calls do nothing).
    void finish();

  private:
    std::ostream& out_;
    bool enabled_;
    std::string what_;
    int total_;
    int done_ = 0;
    bool finished_ = false;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
};

}  // namespace tomato::app
