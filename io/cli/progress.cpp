#include "io/cli/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace attain::cli {

namespace {
std::function<void(const Progress&)> g_listener;
}

void set_progress_listener(std::function<void(const Progress&)> listener) { g_listener = std::move(listener); }

ProgressLine::ProgressLine(int expected_tasks, std::string label, bool force)
    : enabled_(force || ::isatty(STDERR_FILENO) == 1),
      expected_(expected_tasks),
      best_(std::numeric_limits<double>::infinity()),
      label_(std::move(label)),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_),
      last_told_(start_) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::task_done(double value) {
  ++done_;
  if (std::isnan(value))
    ++failed_;
  else if (value < best_)
    best_ = value;
  const auto now = std::chrono::steady_clock::now();
  if (g_listener && (now - last_told_ > std::chrono::milliseconds(100) || done_ == 1)) {
    last_told_ = now;
    tell(false);
  }
  if (enabled_ && (now - last_draw_ > std::chrono::milliseconds(100) || done_ == 1)) {
    last_draw_ = now;
    draw(false);
  }
}

void ProgressLine::tell(bool finished) {
  Progress p;
  p.done = done_;
  p.expected = std::max(expected_, done_);
  p.failed = failed_;
  p.best = best_;
  p.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  p.finished = finished;
  g_listener(p);
}

void ProgressLine::draw(bool final_draw) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int expected = std::max(expected_, done_);
  const double eta = done_ > 0 ? elapsed / done_ * (expected - done_) : 0.0;
  char line[200];
  std::snprintf(line, sizeof line, "%s %d/~%d tasks, %.1f s, ETA ~%.1f s, %s %.3g%s", final_draw ? "done" : "[attain]",
                done_, expected, elapsed, eta, label_.c_str(), best_,
                failed_ > 0 ? (", " + std::to_string(failed_) + " failed").c_str() : "");
  std::fprintf(stderr, "\r%-100s", line);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressLine::finish() {
  if (g_listener && done_ > 0 && !told_final_) {
    told_final_ = true;
    tell(true);
  }
  if (drawn_) {
    std::fprintf(stderr, "\r%-100s\r", "");
    std::fflush(stderr);
    drawn_ = false;
  }
  enabled_ = false;
}

}  // namespace attain::cli
