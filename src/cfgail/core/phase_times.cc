#include "cfgail/core/phase_times.h"

namespace cfgail {
namespace {

// this thread's sink and innermost open phase
thread_local PhaseTimes* installed = nullptr;
thread_local ScopedPhase* innermost = nullptr;

}  // namespace

void PhaseTimes::Add(const char* phase, double seconds) {
  Total& total = totals_[phase];
  total.seconds += seconds;
  ++total.calls;
}

PhaseTimes* InstallPhaseTimes(PhaseTimes* sink) {
  PhaseTimes* previous = installed;
  installed = sink;
  return previous;
}

ScopedPhase::ScopedPhase(const char* phase) : phase_(phase), sink_(installed) {
  if (!sink_) return;
  parent_ = innermost;
  innermost = this;
  start_ = std::chrono::steady_clock::now();
}

ScopedPhase::~ScopedPhase() {
  if (!sink_) return;
  // this phase's own time, then its whole span counted as nested time of the enclosing phase
  const double span =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  sink_->Add(phase_, span - nested_seconds_);
  if (parent_) parent_->nested_seconds_ += span;
  innermost = parent_;
}

}  // namespace cfgail
