#include "cfgail/train/memory_estimate.h"

#include <algorithm>
#include <numeric>

#include "cfgail/core/error.h"
#include "cfgail/core/memory.h"

namespace cfgail::train {
namespace {

constexpr double kFloat = 4.0;
// The factors below are floats per parameter and per (batch row x hidden unit), measured as the
// peak RSS of a 1-epoch FetchReach cf-goalgail run over the default config's (218 MB) with one
// size raised: ddpg.hidden [4096]x3 +2.58 GB, batch_size 262144 +2.27 GB,
// discriminator.batch_size 262144 +7.85 GB, scm.batch_size 262144 +2.27 GB (CliTest checks
// that the estimate stays within 2x of such runs).
constexpr double kProcessBytes = 2.2e8;  // LibTorch, MuJoCo, the env and small buffers
constexpr double kDdpgCopies = 10;  // weights, gradients, moments, targets, act cache, checkpoint
constexpr double kDdpgBatch = 3;    // the batch through actor, critic and target critic
constexpr double kNetCopies = 6;    // D's and the VAEs' weights, gradients, moments, checkpoint
constexpr double kDBatch = 10;    // both sides, the penalty's interpolates and its double backward
constexpr double kScmBatch = 18;  // a batch through both VAEs' encoders and decoders

// weights and biases of an MLP in -> hidden... -> out
double Parameters(int in, const std::vector<int>& hidden, int out) {
  double n = 0;
  int width = in;
  for (int h : hidden) {
    n += (width + 1.0) * h;
    width = h;
  }
  return n + (width + 1.0) * out;
}

// bytes of `floats_per_unit` floats for each of `rows` rows and each hidden unit
double BatchBytes(double floats_per_unit, double rows, const std::vector<int>& hidden) {
  return floats_per_unit * rows * std::accumulate(hidden.begin(), hidden.end(), 0.0) * kFloat;
}

}  // namespace

std::vector<MemoryPart> EstimateMemory(const TrainConfig& c, AgentDims dims, int horizon) {
  const int sga = dims.obs + dims.goal + dims.action;
  const bool cf = c.method == Method::kCfGoalGail;
  // the actor's input: (s, g), with the motivator m for cf-goalgail (m alone with "motivator")
  const int sg = dims.obs + dims.goal;
  const int actor_in = cf ? (c.PolicyOnMotivatorOnly() ? 0 : sg) + c.scm.m_dim : sg;
  // an episode in a buffer: obs and achieved goals [T+1], goals and actions [T] (a buffer fills
  // as the run goes: counted full)
  const double episode =
      kFloat * ((horizon + 1.0) * (dims.obs + dims.goal) + horizon * (dims.goal + dims.action));
  const double ddpg = Parameters(actor_in, c.ddpg.hidden, dims.action) +
                      Parameters(actor_in + dims.action, c.ddpg.hidden, 1);
  std::vector<MemoryPart> parts = {
      {"", kProcessBytes},
      {"ddpg.hidden", kDdpgCopies * kFloat * ddpg},
      {"batch_size", BatchBytes(kDdpgBatch, c.batch_size + c.expert_mix, c.ddpg.hidden), true},
      {"buffer_episodes", c.buffer_episodes * episode}};
  if (c.UsesDemos()) {
    const double d = Parameters(sga, c.discriminator.hidden, 1);
    parts.push_back({"discriminator.hidden", kNetCopies * kFloat * d});
    parts.push_back({"discriminator.batch_size",
                     BatchBytes(kDBatch, c.discriminator.batch_size, c.discriminator.hidden),
                     true});
    parts.push_back({"num_demos", c.num_demos * episode});
  }
  if (cf) {
    // the two VAEs, an encoder and a decoder each
    const double latent = std::max(c.scm.u_dim, c.scm.m_dim);
    const double vae =
        Parameters(sga, c.scm.hidden, 2 * latent) + Parameters(latent, c.scm.hidden, sga);
    parts.push_back({"scm.hidden", 2 * kNetCopies * kFloat * vae});
    parts.push_back(
        {"scm.batch_size", BatchBytes(kScmBatch, c.scm.batch_size, c.scm.hidden), true});
  }
  return parts;
}

double PeakBytes(const std::vector<MemoryPart>& parts) {
  double lasting = 0, transient = 0;
  for (const MemoryPart& p : parts) {
    if (p.transient) {
      transient = std::max(transient, p.bytes);
    } else {
      lasting += p.bytes;
    }
  }
  return lasting + transient;
}

void CheckMemory(const TrainConfig& config, AgentDims dims, int horizon) {
  const std::vector<MemoryPart> parts = EstimateMemory(config, dims, horizon);
  const double total = PeakBytes(parts);
  const AvailableMemory available = MemoryAvailable();
  if (total <= available.bytes) return;
  const MemoryPart& largest =
      *std::max_element(parts.begin(), parts.end(), [](const MemoryPart& a, const MemoryPart& b) {
        return a.key.empty() || (!b.key.empty() && a.bytes < b.bytes);
      });
  // the key's value as config.json writes it
  Json value = config.ToJson();
  for (size_t start = 0, dot = 0; dot != std::string::npos; start = dot + 1) {
    dot = largest.key.find('.', start);
    value = value[largest.key.substr(start, dot - start)];
  }
  throw Error(largest.key + "=" + value.dump() + ": the run needs about " + ShownBytes(total) +
              " of memory (this key " + ShownBytes(largest.bytes) + "), and " +
              ShownBytes(available.bytes) + " is available (" + available.limit + ")");
}

}  // namespace cfgail::train
