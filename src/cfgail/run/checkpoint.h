// run: a run's checkpoint/ folder: the agent's files (normalisers, networks, optimisers), both
// replay buffers, and state.json (counters, every RNG's state, the progress rows, and the SHA-256
// of each other file). It is staged beside the run's checkpoint/ and promoted in one atomic swap
// (core/files.h ReplaceWith), so at every instant one complete checkpoint exists; loading checks
// every file's hash before parsing it, so a damaged file is an Error, never a silent resume.
// A run of several ranks (data_parallel.h) writes one checkpoint: rank 0's part where a single
// process writes its files, rank r's (agent files, buffers, its own state.json of counters and RNG
// states) in rank-<r>/, every part into the same staging folder. Rank 0 writes state.json (with
// "ranks" and every part's hashes) and swaps the folder in only when every rank has reported its
// part written and the same learnable state as rank 0's: so a checkpoint holds all ranks or none.
#pragma once

#include <filesystem>

#include "cfgail/train/run_state.h"

namespace cfgail::run {

// Writes run_dir/checkpoint from `run`; removes its staging folder when a write fails.
// Collective with several ranks: every rank calls it, and every rank throws when any part fails.
void SaveCheckpoint(const train::RunState& run, const std::filesystem::path& run_dir);

// Restores `run` (whose config, agent and buffers are built) from run_dir/checkpoint. Throws
// Error naming the file on a missing or damaged file, a hash mismatch, or state that does not
// match the config, or a checkpoint of another number of ranks. Each rank reads its own part.
// `ranks`: the number of ranks whose checkpoint it must be (SizeOf(run.world) to train on).
void LoadCheckpoint(train::RunState& run, const std::filesystem::path& run_dir, int ranks);

// Loads rank 0's networks and normalisers of run_dir/checkpoint into `agent` (built from the
// run's config), each file checked against its hash, and returns the checkpoint's epoch; the
// replay buffers, counters and RNG states are not read. Throws Error like LoadCheckpoint, and for
// a checkpoint whose run id is not `run_id` (run.json's).
int LoadAgent(train::Agent& agent, const std::filesystem::path& run_dir, const std::string& run_id);

}  // namespace cfgail::run
