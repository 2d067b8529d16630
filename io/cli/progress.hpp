// A live progress line on stderr for long runs: tasks done out of an estimate,
// elapsed time, ETA and the best value so far. Drawn only when stderr is a
// terminal (or when forced); called from the single-writer sink, so never concurrently.
#pragma once

#include <chrono>
#include <string>

namespace attain::cli {

class ProgressLine {
 public:
  // expected_tasks: an estimate (a sweep's rounds are adaptive); label: "best phi".
  ProgressLine(int expected_tasks, std::string label, bool force);
  ~ProgressLine();
  void task_done(double value);  // value: the task's φ or cost (NaN: failed)
  void finish();                 // clears the live line

 private:
  void draw(bool final_draw);

  bool enabled_;
  int expected_;
  int done_ = 0;
  int failed_ = 0;
  double best_;
  std::string label_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drawn_ = false;
};

}  // namespace attain::cli
