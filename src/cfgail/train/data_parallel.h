// train: what Algorithm 1 and the trainer do across the ranks of one data-parallel run (issue:
// baselines HER's MPI semantics): each rank rolls out and updates on its own data, the modules
// keep the learnable state the same (methods.h), and these helpers combine the per-rank numbers
// of an epoch. With one rank (world null) each returns its input.
#pragma once

#include "cfgail/core/collective.h"
#include "cfgail/train/agent.h"

namespace cfgail::train {

// Every metric <- its mean over the ranks (the ranks have the same keys).
void AverageOverRanks(Metrics& metrics, Collective* world);

// The sum of `value` over the ranks.
double SumOverRanks(double value, Collective* world);

// Whether item i of a list split round-robin over the ranks is this rank's.
inline bool RankOwns(int i, const Collective* world) { return i % SizeOf(world) == RankOf(world); }

}  // namespace cfgail::train
