// RunLock: a second process is refused with the holder's PID; a dead holder does not block.
#include "cfgail/core/run_lock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "tests/test_fixtures.h"

namespace cfgail {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) { return FreshTempDir("cfgail_run_lock_test_" + name); }

TEST(RunLockTest, SecondProcessIsRefusedUntilTheHolderDies) {
  const fs::path dir = FreshDir("holder");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  // the child takes the lock, says so, and waits to be killed
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const RunLock lock(dir);
    const char byte = 1;
    if (write(ready[1], &byte, 1) != 1) _exit(1);
    while (true) pause();
  }
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1);
  ExpectError([&] { RunLock lock(dir); },
              {dir.string() + ": in use by another process (pid " + std::to_string(child) + ")"});
  // a killed holder leaves the file but not the lock
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  {
    const RunLock lock(dir);
    EXPECT_EQ(ReadFile(dir / ".lock"), std::to_string(getpid()) + "\n");
    // a second lock in the holder's own process names that, not "another process"
    ExpectError([&] { RunLock again(dir); }, {dir.string() + ": already open in this process"});
  }
  EXPECT_NO_THROW(RunLock after_release(dir));
  close(ready[0]);
  close(ready[1]);
}

TEST(RunLockTest, MissingFolderNamesThePath) {
  ExpectError([] { RunLock lock("/nonexistent/cfgail_run"); },
              {"/nonexistent/cfgail_run/.lock", "No such file or directory"});
}

}  // namespace
}  // namespace cfgail
