#pragma once
// A one-line progress display for long commands (`tomato bench`, `study`, `stability`):
// "bench sph: 3/8 dfsph 1e4, 1 thread  42 s left", redrawn in place with '\r'. Callers
// enable it only when the stream is a terminal (isatty(fileno(stderr))), so scripts and
// logs get nothing. The time left is the mean time of the finished items times the items
// still to run; it appears once one item has finished. Safe to call from several threads
// (the parallel runs of `study` and `stability` report as they finish).
#include <chrono>
#include <iosfwd>
#include <mutex>
#include <string>

namespace tomato::app {

class Progress {
  public:
    // out: where the line goes (stderr); enabled: false writes nothing at all; what: the
    // command ("bench sph"); total: how many items will be announced with advance().
    Progress(std::ostream& out, bool enabled, std::string what, int total);
    // Ends the line if it was drawn and finish() was not called (e.g. on an exception).
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // The next item starts: the count goes up by one and `label` says what runs (items
    // run one after another).
    void advance(std::string label);
    // An item finished: the count goes up by one and `label` says which (items run side
    // by side, in any order).
    void done(std::string label);
    // All items are done: "what: total/total done in N s" and a newline.
    void finish();

  private:
    void show(const std::string& label, int finished);
    void draw(const std::string& line);

    std::ostream& out_;
    bool enabled_;
    std::string what_;
    int total_;
    int count_ = 0;
    bool open_ = false;            // a line is drawn and not ended
    std::size_t last_length_ = 0;  // to blank a longer previous line
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::mutex mutex_;
};

// "42 s", "7 min", "1 h 05 min": a duration for a progress line.
std::string formatDuration(double seconds);

}  // namespace tomato::app
