// train/memory_estimate: the memory a run will take, estimated from its config before anything
// is allocated: the networks with their gradients, Adam moments and targets, the activations of
// a batch, and the replay buffers, each part under the config key that sets its size. A run that
// cannot fit is refused with one line naming that key (cfgail train, resume, eval, render,
// load_policy), instead of an allocation failure part way through.
#pragma once

#include <string>
#include <vector>

#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"

namespace cfgail::train {

// One part of the estimate: the config key that sizes it, and its bytes.
struct MemoryPart {
  std::string key;  // e.g. "ddpg.hidden", "batch_size", "buffer_episodes"
  double bytes = 0.0;
  bool transient = false;  // a batch's activations: alive during one network's update only
};

// The parts for `config` on a task of `dims` and `horizon` steps (the process itself as "" ):
// only those of the networks and buffers its method builds.
std::vector<MemoryPart> EstimateMemory(const TrainConfig& config, AgentDims dims, int horizon);

// The peak of `parts`: every lasting part and the largest transient one (one update at a time).
double PeakBytes(const std::vector<MemoryPart>& parts);

// Throws Error when the estimate is more than the memory this process may still allocate
// (core/memory.h): "<key>=<value>: the run needs about X of memory (this key Y), Z is available
// (<limit>)", naming the largest part's key.
void CheckMemory(const TrainConfig& config, AgentDims dims, int horizon);

}  // namespace cfgail::train
