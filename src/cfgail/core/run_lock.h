// RunLock: at most one process works in a run directory at a time. The lock is flock(2) on
// DIR/.lock, held for the RunLock's lifetime; the holder's PID is written into the file so a
// refused process can name it. The kernel drops the lock when the holder exits, however it exits,
// so a lock left by a dead process never blocks.
#pragma once

#include <filesystem>

namespace cfgail {

// Whether `lock` reads as a run lock file: empty (being created) or the PID RunLock writes.
bool IsRunLockFile(const std::filesystem::path& lock);

class RunLock {
 public:
  // Locks `dir`, which must exist. Throws Error "<dir>: in use by another process (pid N)" when
  // another process holds it ("already open in this process" when this one does), or naming the
  // path and the OS reason when the lock file fails.
  explicit RunLock(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace cfgail
