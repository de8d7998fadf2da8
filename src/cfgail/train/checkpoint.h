// train: a run's checkpoint/ folder: the agent's files (normalisers, networks, optimisers), both
// replay buffers, and state.json (counters, every RNG's state, the progress rows, and the SHA-256
// of each other file). It is staged beside the run's checkpoint/ and promoted in one atomic swap
// (core/files.h ReplaceWith), so at every instant one complete checkpoint exists; loading checks
// every file's hash before parsing it, so a damaged file is an Error, never a silent resume.
#pragma once

#include <filesystem>

#include "cfgail/train/run_state.h"

namespace cfgail::train {

// Writes run_dir/checkpoint from `run`; removes its staging folder when a write fails.
void SaveCheckpoint(const RunState& run, const std::filesystem::path& run_dir);

// Restores `run` (whose config, agent and buffers are built) from run_dir/checkpoint. Throws
// Error naming the file on a missing or damaged file, a hash mismatch, or state that does not
// match the config.
void LoadCheckpoint(RunState& run, const std::filesystem::path& run_dir);

}  // namespace cfgail::train
