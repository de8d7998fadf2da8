#include "cfgail/core/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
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

// the PID the holder wrote, or "unknown" while it has not written it yet
std::string HolderPid(int fd) {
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

RunLock::RunLock(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / ".lock";
  const auto fail = [&](const std::string& what, int error) {
    if (fd_ >= 0) close(fd_);
    throw Error(path.string() + ": " + what + " (" + std::strerror(error) + ")");
  };
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot open the run lock", errno);
  // a held lock names its holder
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    if (error != EWOULDBLOCK) fail("cannot lock", error);
    const std::string holder = HolderPid(fd_);
    close(fd_);
    if (holder == std::to_string(getpid())) {
      throw Error(dir.string() + ": already open in this process (one run is opened once at a "
                  "time, e.g. one load_policy: let the first go before opening it again)");
    }
    throw Error(dir.string() + ": in use by another process (pid " + holder + ")");
  }
  // ours: record the PID
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd_, 0) != 0) fail("cannot write the run lock", errno);
  if (pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    fail("cannot write the run lock", errno);
  }
}

RunLock::~RunLock() { close(fd_); }

}  // namespace cfgail
