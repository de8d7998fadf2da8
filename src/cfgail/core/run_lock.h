// RunLock: one writer per run directory, or any number of readers. The lock is flock(2) on
// DIR/.lock, held for the RunLock's lifetime: exclusive for a writer (train, eval), shared for a
// reader (render, load_policy, refit-d), which only reads the run and so works on read-only
// storage too. A writer writes its PID into the file. A refused process names the holder (from
// /proc/locks, else that PID). The kernel drops the lock when the holder exits, however it exits,
// so a lock left by a dead process never blocks.
#pragma once

#include <filesystem>

namespace cfgail {

// Whether `lock` reads as a run lock file: empty (being created) or the PID RunLock writes.
bool IsRunLockFile(const std::filesystem::path& lock);

// kWrite: exclusive, the holder may change the run; kRead: shared with other readers.
enum class LockMode { kWrite, kRead };

class RunLock {
 public:
  // Locks `dir`, which must exist. Throws Error "<dir>: in use by another process (pid N)" when a
  // process holds a lock that `mode` conflicts with ("already open in this process" when this one
  // does), or naming the path and the OS reason when the lock file fails. A reader of a run
  // without a .lock on storage it cannot write needs none (no writer can work there either).
  explicit RunLock(const std::filesystem::path& dir, LockMode mode = LockMode::kWrite);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace cfgail
