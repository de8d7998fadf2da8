#include "cfgail/data/hdf5_validation.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include "cfgail/core/error.h"

namespace cfgail::data {
namespace {

// the child: dies by a fault's own signal (no crash handler of the parent's libraries or a
// sanitizer's runs), is quiet, bounded in time even if the parent dies, and runs no exit handlers
// of the parent's libraries (LibTorch's included): _exit
[[noreturn]] void RunChild(const std::function<void()>& walk, std::chrono::milliseconds timeout) {
  for (const int fault : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(fault, SIG_DFL);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  alarm(static_cast<unsigned>(timeout.count() / 1000 + 2));
  const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null >= 0) {
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
  }
  try {
    walk();
  } catch (...) {
    // a clean error: the parent's own read reports it
  }
  _exit(0);
}

// the child's wait status, or nothing when it outlived `timeout` (it is then killed and reaped)
bool WaitFor(pid_t child, std::chrono::milliseconds timeout, int& status) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto pause = std::chrono::microseconds(200);
  while (true) {
    const pid_t done = waitpid(child, &status, WNOHANG);
    if (done == child) return true;
    if (done < 0 && errno != EINTR)
      throw Error(std::string("waitpid failed (") + std::strerror(errno) + ")");
    if (std::chrono::steady_clock::now() >= deadline) {
      kill(child, SIGKILL);
      while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
      }
      return false;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(20000));
  }
}

}  // namespace

void ValidateInChild(const std::string& file, const std::function<void()>& walk,
                     std::chrono::milliseconds timeout) {
  // nothing buffered may be written twice, by parent and child
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) {
    throw Error(file + ": cannot start the HDF5 validation process (" + std::strerror(errno) + ")");
  }
  if (child == 0) RunChild(walk, timeout);
  int status = 0;
  const std::string corrupt = file + ": corrupt HDF5 file (validation ";
  if (!WaitFor(child, timeout, status)) {
    throw Error(corrupt + "timed out after " + std::to_string(timeout.count() / 1000) + " s)");
  }
  if (WIFSIGNALED(status)) {
    throw Error(corrupt + "crashed with signal " + std::to_string(WTERMSIG(status)) + ")");
  }
  if (WEXITSTATUS(status) != 0) {
    throw Error(corrupt + "exited with code " + std::to_string(WEXITSTATUS(status)) + ")");
  }
}

}  // namespace cfgail::data
