// Trainer: Algorithm 1 end to end for every method (her, goalgail, cf-goalgail) over a run
// directory: config.json (resolved), run.json (commit, command, BLAS core), demos/ (the
// demonstrations used, Minari layout), progress.csv (one row per epoch), rewards/ (D samples of
// every epoch in samples.csv.gz, per-step D along trajectories), checkpoint/ (written atomically
// every epoch; Resume continues from it).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cfgail/core/collective.h"
#include "cfgail/core/json.h"
#include "cfgail/core/run_lock.h"
#include "cfgail/data/episode.h"
#include "cfgail/expert/policy.h"
#include "cfgail/train/agent.h"
#include "cfgail/train/config.h"

namespace cfgail::run {

class Trainer {
 public:
  // Starts a new run in `run_dir`; throws Error when it already holds one. `command` is stored in
  // run.json. Records the demos (or reads config.demos) and pretrains the SCM.
  // With a `world` of several ranks (data_parallel.h) every rank calls it and trains its share,
  // and config.ranks becomes their number; rank 0 alone writes the run directory, but the
  // checkpoint, where each rank writes its part (checkpoint.h). `world` must outlive the trainer.
  static std::unique_ptr<Trainer> Create(const train::TrainConfig& config,
                                         const std::filesystem::path& run_dir,
                                         const std::string& command = "",
                                         Collective* world = nullptr);
  // Continues the run in `run_dir` from its last checkpoint; throws Error when `run_dir` is not
  // a run or its checkpoint is corrupt or does not match its config.
  // With epochs > 0 the run's budget becomes `epochs` (at least the epochs done), written back to
  // config.json: a finished run can be extended. A run resumes on the number of ranks it started
  // on (config.json "ranks"); another number is an Error naming both.
  static std::unique_ptr<Trainer> Resume(const std::filesystem::path& run_dir, int epochs = 0,
                                         Collective* world = nullptr);
  // Opens the run in `run_dir` at its last checkpoint to act, evaluate and probe in this one
  // process (`cfgail eval`, render, refit-d, the Python module): rank 0's part for a run of
  // several ranks, whose Train is then the Resume Error. kRead shares the run with other readers
  // (and works on read-only storage): for callers that write nothing into it; kWrite (eval, which
  // writes eval.json) holds it alone.
  static std::unique_ptr<Trainer> Open(const std::filesystem::path& run_dir, LockMode mode);
  // Appends {commit, command, from_epoch, blas_core} of a resumed training call to run.json's
  // "resumes". Returns a warning when the run last trained on another OpenBLAS core
  // (nn::BlasCore: its float results differ), else "". Does nothing on ranks other than 0.
  std::string RecordResume(const std::string& command);
  ~Trainer();

  // Trains until the config's epochs are done; with stop_after > 0, stops after that many epochs
  // of this call. A progress line goes to stderr unless quiet (rank 0's only).
  void Train(int stop_after = 0, bool quiet = false);

  int EpochsDone() const;
  const train::TrainConfig& Config() const;
  // the last epoch's test success rate (0 before the first epoch)
  double LastTestSuccess() const;
  // The current deterministic policy (what test episodes and `cfgail eval` run).
  expert::Policy& Policy();
  // `episodes` episodes of the current deterministic policy, seeded from `seed`.
  std::vector<data::Episode> TestEpisodes(int episodes, uint64_t seed);
  // Success rate of TestEpisodes(episodes, seed).
  double Evaluate(int episodes, uint64_t seed);
  // D(s_t, g, a_t) [T] along an episode; empty for her (no discriminator).
  std::vector<float> EpisodeRewards(const data::Episode& episode);
  // the run's demonstrations (its demos/ dataset)
  const std::vector<data::Episode>& Demos() const;
  // A fresh D with `config` in place of the run's, trained alone for `cycles` cycles of D
  // updates (eq. 7 / eq. 8) on the checkpoint's policy and expert buffers, with the policy, the
  // SCM and the normalisers frozen; torch, the buffers' sampling and the counterfactuals seeded
  // from `seed`. Returns the last cycle's mean metrics; writes nothing. Throws Error for her.
  train::Metrics RefitDiscriminator(const gail::DiscriminatorConfig& config, int cycles,
                                    uint64_t seed);

 private:
  struct Impl;
  explicit Trainer(std::unique_ptr<Impl> impl);
  // Resume (to_train) and Open
  static std::unique_ptr<Trainer> Load(const std::filesystem::path& run_dir, int epochs,
                                       Collective* world, bool to_train, LockMode mode);
  std::unique_ptr<Impl> impl_;
};

// The progress.csv columns, in order.
const std::vector<std::string>& ProgressColumns();

}  // namespace cfgail::run
