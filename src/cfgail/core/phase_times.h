// PhaseTimes: where the time of a training cycle goes. Library code marks its phases with
// ScopedPhase("d/grad_penalty"); while a PhaseTimes is installed (by `cfgail bench update`, or
// anyone who asks), each phase's wall time is added to it, exclusive of the phases nested inside
// it, so the phases of one run add up to the time they cover. With none installed a ScopedPhase
// costs one load and one branch. One thread: the sink is this thread's.
#pragma once

#include <chrono>
#include <map>
#include <string>

namespace cfgail {

class PhaseTimes {
 public:
  // seconds and calls per phase name
  struct Total {
    double seconds = 0.0;
    long calls = 0;
  };
  void Add(const char* phase, double seconds);
  const std::map<std::string, Total>& Totals() const { return totals_; }
  void Clear() { totals_.clear(); }

 private:
  std::map<std::string, Total> totals_;
};

// Installs `sink` for this thread (null: timing off) and returns the previous one.
PhaseTimes* InstallPhaseTimes(PhaseTimes* sink);

// Times its scope as `phase` (a string that outlives the scope, e.g. a literal) into the
// installed PhaseTimes, less the time of the ScopedPhases opened inside it.
class ScopedPhase {
 public:
  explicit ScopedPhase(const char* phase);
  ~ScopedPhase();
  ScopedPhase(const ScopedPhase&) = delete;
  ScopedPhase& operator=(const ScopedPhase&) = delete;

 private:
  const char* phase_;
  PhaseTimes* sink_;
  ScopedPhase* parent_ = nullptr;
  std::chrono::steady_clock::time_point start_;
  double nested_seconds_ = 0.0;  // time of the phases nested inside this one
};

}  // namespace cfgail
