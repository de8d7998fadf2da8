#include "cfgail/core/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"

namespace cfgail {
namespace {

// whether `text` is a lock file's PID line, "<digits>\n"
bool IsPidLine(const std::string& text) {
  return text.size() > 1 && text.size() < 16 && text.back() == '\n' &&
         text.find_first_not_of("0123456789") == text.size() - 1;
}

// the PID of a process holding a flock on the file of `fd` (another's first), from /proc/locks
// ("1: FLOCK  ADVISORY  READ 1234 fe:00:5316644 0 EOF"), or "" where it lists none
std::string LockerFromProcLocks(int fd) {
  struct stat info;
  if (fstat(fd, &info) != 0) return "";
  char file[64];
  std::snprintf(file, sizeof(file), "%02x:%02x:%lu", major(info.st_dev), minor(info.st_dev),
                static_cast<unsigned long>(info.st_ino));
  std::ifstream locks("/proc/locks");
  std::string line, own;
  while (std::getline(locks, line)) {
    std::istringstream fields(line);
    std::string id, kind, advisory, access, pid, where;
    fields >> id >> kind >> advisory >> access >> pid >> where;
    if (kind != "FLOCK" || where != file) continue;
    if (pid != std::to_string(getpid())) return pid;
    own = pid;
  }
  return own;
}

// the holder's PID: from /proc/locks, else the one a writer wrote, else "unknown"
std::string HolderPid(int fd) {
  const std::string locker = LockerFromProcLocks(fd);
  if (!locker.empty()) return locker;
  char text[32] = {};
  const ssize_t n = pread(fd, text, sizeof(text) - 1, 0);
  const std::string pid = n > 0 ? std::string(text, static_cast<size_t>(n)) : "";
  const size_t end = pid.find_first_not_of("0123456789");
  return pid.empty() || end == 0 ? "unknown" : pid.substr(0, end);
}

}  // namespace

bool IsRunLockFile(const std::filesystem::path& lock) {
  const std::string text = ReadFile(lock);
  return text.empty() || IsPidLine(text);
}

RunLock::RunLock(const std::filesystem::path& dir, LockMode mode) {
  const std::filesystem::path path = dir / ".lock";
  const auto fail = [&](const std::string& what, int error) {
    if (fd_ >= 0) close(fd_);
    throw Error(path.string() + ": " + what + " (" + std::strerror(error) + ")");
  };
  const bool reader = mode == LockMode::kRead;
  // a reader opens an existing lock file read-only, so that read-only storage serves it
  fd_ = reader ? open(path.c_str(), O_RDONLY | O_CLOEXEC) : -1;
  if (fd_ < 0) fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int error = errno;
    if (reader && (error == EROFS || error == EACCES || error == EPERM)) return;  // none needed
    fail("cannot open the run lock", error);
  }
  // a held lock names its holder
  if (flock(fd_, (reader ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const int error = errno;
    if (error != EWOULDBLOCK) fail("cannot lock", error);
    const std::string holder = HolderPid(fd_);
    close(fd_);
    if (holder == std::to_string(getpid())) {
      throw Error(dir.string() +
                  ": already open in this process (a run is written by one "
                  "trainer at a time: let the other go before opening it again)");
    }
    throw Error(dir.string() + ": in use by another process (pid " + holder + ")");
  }
  if (reader) return;
  // a writer's: record the PID
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd_, 0) != 0) fail("cannot write the run lock", errno);
  if (pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    fail("cannot write the run lock", errno);
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace cfgail
