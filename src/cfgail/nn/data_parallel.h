// nn: data parallelism for torch modules over a Collective (core/collective.h): the gradients of
// a parameter list averaged over the ranks before each optimiser step, the initial parameters
// broadcast from rank 0, and a digest of tensors that shows whether the ranks hold the same ones.
// Without a world (null) or on one rank each call does nothing, so one process computes exactly
// what it computes without them.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "cfgail/core/collective.h"

namespace cfgail::nn {

// The float32 gradients of `params` <- their mean over the ranks (one Sum over all of them).
void AverageGradients(const std::vector<torch::Tensor>& params, Collective* world);

// The float32 `tensors` <- rank 0's, in place (under NoGradGuard).
void BroadcastFromRank0(const std::vector<torch::Tensor>& tensors, Collective* world);

// The SHA-256 of the tensors' bytes, in order (hex).
std::string TensorsDigest(const std::vector<torch::Tensor>& tensors);

}  // namespace cfgail::nn
