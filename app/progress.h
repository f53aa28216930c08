#pragma once
// A one-line progress display for long work ("t = 1.20 / 2.00 s, 5400 steps/s").
// It redraws in place on a terminal and stays silent when stderr is not a
// TTY (logs, CI) or when the user asked for --quiet.

#include <chrono>
#include <string>

namespace octoarm {

class ProgressLine {
 public:
  // `enabled` false silences it regardless of the terminal.
  explicit ProgressLine(bool enabled);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Redraws the line, at most every 100 ms.
  void Update(const std::string& text);
  // Clears the line (call before printing anything else).
  void Finish();
  bool active() const { return active_; }

 private:
  bool active_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace octoarm
