#include "cfgail/core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace cfgail {

std::string FormatDuration(double seconds) {
  if (seconds < 0) seconds = 0;
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lds", s);
  }
  return buf;
}

ProgressLine::ProgressLine(std::string what, long total, double min_interval_s)
    : what_(std::move(what)),
      total_(total),
      min_interval_s_(min_interval_s),
      tty_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

double ProgressLine::ElapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::Update(long done, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  // always print the last unit; otherwise throttle
  if (done < total_ && printed_ && since < (tty_ ? 0.2 : min_interval_s_)) return;
  last_print_ = now;
  printed_ = true;
  const double elapsed = ElapsedSeconds();
  const double eta = done > 0 ? elapsed * static_cast<double>(total_ - done) / done : 0.0;
  std::fprintf(stderr, "%s%s %ld/%ld  %s  elapsed %s  ETA %s%s", tty_ ? "\r\033[K" : "",
               what_.c_str(), done, total_, extra.c_str(), FormatDuration(elapsed).c_str(),
               FormatDuration(eta).c_str(), tty_ ? "" : "\n");
  std::fflush(stderr);
}

void ProgressLine::Finish() {
  if (tty_ && printed_) std::fprintf(stderr, "\n");
}

}  // namespace cfgail
