// nn: checkpoint archives. Every checkpoint file of a network (DDPG, D, the causal model) is one
// LibTorch archive opened by a signature string (the module and its shapes), serialised in
// memory and written atomically; reading checks the signature before any tensor and turns
// LibTorch's errors into one Error naming the file. Includes LibTorch.
#pragma once

#include <torch/torch.h>

#include <functional>
#include <string>

namespace cfgail::nn {

// Writes `archive`, with `signature` under "signature", to `path` atomically.
void SaveArchive(torch::serialize::OutputArchive& archive, const std::string& signature,
                 const std::string& path);

// Reads `path`, checks that its signature equals `signature`, then hands the archive to `read`.
// A missing file, another signature or a LibTorch error inside `read` is an Error
// "<path>: not a readable <what> checkpoint (...)". An archive without a signature (DDPG's before
// it had one) is left to the checks of `read`.
void LoadArchive(const std::string& path, const std::string& what, const std::string& signature,
                 const std::function<void(torch::serialize::InputArchive&)>& read);

// A module's or an optimiser's state (anything with save/load of an archive) saved into /
// loaded from the sub-archive `name`.
template <typename T>
void WriteState(torch::serialize::OutputArchive& archive, const std::string& name, T& state) {
  torch::serialize::OutputArchive sub;
  state.save(sub);
  archive.write(name, sub);
}
template <typename T>
void ReadState(torch::serialize::InputArchive& archive, const std::string& name, T& state) {
  torch::serialize::InputArchive sub;
  archive.read(name, sub);
  state.load(sub);
}

}  // namespace cfgail::nn
