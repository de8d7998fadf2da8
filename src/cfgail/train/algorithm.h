// train: Algorithm 1 of the paper in one function; her and goalgail run it too, each method
// saying what it does at the steps it has no component for (methods.h).
#pragma once

#include <functional>

#include "cfgail/core/progress.h"
#include "cfgail/train/run_state.h"

namespace cfgail::train {

// What the caller does at the end of each epoch (run/trainer.cc).
struct EpochEnd {
  // completes the epoch's progress row with the test episodes and probes
  std::function<void(Metrics& row)> evaluate;
  // writes the checkpoint and the logs of run.rows
  std::function<void()> save;
};

// Runs Algorithm 1 on `run` from its current epoch up to `last_epoch`. Each epoch's row (mean
// losses, counters, train success, updates/s, then `end.evaluate`'s columns and the wall time)
// is appended to run.rows before `end.save`. `progress` (may be null) shows the cycles.
// With several ranks (run.world) every rank runs it on its own episodes and batches; the row's
// metrics are means over the ranks, its episodes and env_steps sums.
void RunAlgorithm1(RunState& run, int last_epoch, const EpochEnd& end, ProgressLine* progress);

}  // namespace cfgail::train
