#include "app/progress.h"

#include <cstdio>
#include <utility>

namespace tomato::app {

namespace {

std::string duration(double seconds) {
    char buf[32];
    if (seconds < 60)
        std::snprintf(buf, sizeof buf, "%.0f s", seconds);
    else if (seconds < 3600)
        std::snprintf(buf, sizeof buf, "%d min %02d s", int(seconds) / 60, int(seconds) % 60);
    else
        std::snprintf(buf, sizeof buf, "%d h %02d min", int(seconds) / 3600,
                      int(seconds) / 60 % 60);
    return buf;
}

}  // namespace

Progress::Progress(std::ostream& out, bool enabled, std::string what, int total)
    : out_(out),
      enabled_(enabled),
      what_(std::move(what)),
      total_(total),
      start_(std::chrono::steady_clock::now()) {
    if (enabled_) out_ << what_ << ": 0/" << total_ << std::flush;
}

Progress::~Progress() { finish(); }

void Progress::advance(std::string label) {
    std::lock_guard lock(mutex_);
    ++done_;
    if (!enabled_ || finished_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::string line = what_ + ": " + std::to_string(done_) + "/" + std::to_string(total_) + "  " +
                       label + "  elapsed " + duration(elapsed);
    if (done_ < total_) line += ", about " + duration(elapsed / done_ * (total_ - done_)) + " left";
    // \33[K clears what a longer previous line left behind.
    out_ << '\r' << line << "\33[K" << std::flush;
}

void Progress::finish() {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
    if (enabled_) out_ << '\n' << std::flush;
}

}  // namespace tomato::app
