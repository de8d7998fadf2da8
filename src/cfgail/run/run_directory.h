// run: the life of a run directory. A new run claims a new or empty folder (or an unfinished
// start of cfgail's own) under the folder's lock, marks it as a start in progress until its
// config.json is written, and leaves nothing behind when the start fails; an existing run (a
// folder with config.json) is opened under its lock, a writer's stale staging removed first.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "cfgail/core/run_lock.h"

namespace cfgail::run {

// Writes a new run's files into `run_dir`, given the lock this process holds on it; the start is
// complete once its config.json exists, which it writes last.
using WriteFirstFiles = std::function<void(std::unique_ptr<RunLock> lock)>;

// Starts a run in `run_dir`: refuses, before writing anything, a folder that holds a run or
// anything else of the user's (Error naming the folder and what it holds); creates the folder,
// takes its lock, removes what an unfinished start left, marks the folder, and calls `write`.
// When `write` throws, what the start wrote goes, then the folders it created while they are
// empty (another's files stay), and the error propagates.
void StartRunDirectory(const std::filesystem::path& run_dir, const WriteFirstFiles& write);

// Throws Error when `run_dir` is not a run (no config.json).
void CheckIsRun(const std::filesystem::path& run_dir);

// The lock of the run in `run_dir` in `mode`; a writer (alone in the run) first removes the
// staging files a killed process of the run left.
std::unique_ptr<RunLock> LockRun(const std::filesystem::path& run_dir, LockMode mode);

// A new run's id: 16 hex digits from the OS's entropy (never from the run's seeded RNGs).
std::string NewRunId();

}  // namespace cfgail::run
