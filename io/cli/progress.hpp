// A live progress line on stderr for long runs: tasks done out of an estimate,
// elapsed time, ETA and the best value so far. Drawn only when stderr is a
// terminal (or when forced); called from the single-writer sink, so never concurrently.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace attain::cli {

// What a progress line shows, for a listener of the host (the Python module's callback).
struct Progress {
  int done = 0, expected = 0, failed = 0;
  double best = 0.0;  // the best φ or cost so far (inf: none yet)
  double elapsed_seconds = 0.0;
  bool finished = false;  // the last call of the run
};
// Called (from the single-writer sink, never concurrently) at most every 0.1 s, after
// the first task and at the end; empty: none. Set between commands, not during one.
void set_progress_listener(std::function<void(const Progress&)> listener);

class ProgressLine {
 public:
  // expected_tasks: an estimate (a sweep's rounds are adaptive); label: "best phi".
  ProgressLine(int expected_tasks, std::string label, bool force);
  ~ProgressLine();
  void task_done(double value);  // value: the task's φ or cost (NaN: failed)
  void finish();                 // clears the live line

 private:
  void draw(bool final_draw);
  void tell(bool finished);  // to the listener

  bool enabled_;
  int expected_;
  int done_ = 0;
  int failed_ = 0;
  double best_;
  std::string label_;
  std::chrono::steady_clock::time_point start_, last_draw_, last_told_;
  bool drawn_ = false;
  bool told_final_ = false;
};

}  // namespace attain::cli
