// ProgressLine: one self-overwriting status line on stderr for long work (episodes, steps/s,
// success rate, ETA). On a non-terminal it prints a plain line every `min_interval_s` instead.
#pragma once

#include <chrono>
#include <string>

namespace cfgail {

class ProgressLine {
 public:
  // `total` units of work (epochs, episodes); `what` names them in the line.
  ProgressLine(std::string what, long total, double min_interval_s = 2.0);

  // Reports that `done` units are finished; `extra` is appended ("success 0.80  4,120 steps/s").
  void Update(long done, const std::string& extra = "");
  // Ends the line (prints a newline on a terminal).
  void Finish();

  double ElapsedSeconds() const;

 private:
  std::string what_;
  long total_;
  double min_interval_s_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  bool printed_ = false;
};

// "1h02m", "3m05s", "12s"
std::string FormatDuration(double seconds);

}  // namespace cfgail
