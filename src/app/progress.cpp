#include "app/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace tomato::app {

std::string formatDuration(double seconds) {
    const long s = std::lround(std::max(seconds, 0.0));
    if (s < 100) return std::to_string(s) + " s";
    const long minutes = (s + 30) / 60;
    if (minutes < 60) return std::to_string(minutes) + " min";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", minutes / 60, minutes % 60);
    return buf;
}

Progress::Progress(std::ostream& out, bool enabled, std::string what, int total)
    : out_(out), enabled_(enabled), what_(std::move(what)), total_(total) {}

Progress::~Progress() {
    if (open_) out_ << '\n' << std::flush;
}

void Progress::advance(std::string label) {
    std::lock_guard lock(mutex_);
    ++count_;
    show(label, count_ - 1);
}

void Progress::done(std::string label) {
    std::lock_guard lock(mutex_);
    ++count_;
    show(label, count_);
}

void Progress::show(const std::string& label, int finished) {
    if (!enabled_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::string line =
        what_ + ": " + std::to_string(count_) + "/" + std::to_string(total_) + " " + label;
    if (finished > 0 && total_ > finished)
        line += "  " + formatDuration(elapsed / finished * (total_ - finished)) + " left";
    draw(line);
}

void Progress::finish() {
    std::lock_guard lock(mutex_);
    if (!enabled_ || !open_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    draw(what_ + ": " + std::to_string(count_) + "/" + std::to_string(total_) + " done in " +
         formatDuration(elapsed));
    out_ << '\n' << std::flush;
    open_ = false;
    last_length_ = 0;
}

void Progress::draw(const std::string& line) {
    out_ << '\r' << line;
    if (line.size() < last_length_) out_ << std::string(last_length_ - line.size(), ' ');
    out_ << std::flush;
    last_length_ = line.size();
    open_ = true;
}

}  // namespace tomato::app
