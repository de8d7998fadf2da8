// RunLock: a second process is refused with the holder's PID; a dead holder does not block;
// readers share a run that a writer holds alone, also on read-only storage.
#include "cfgail/core/run_lock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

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

// a child process that takes `mode` on `dir`, says so through a pipe, and waits to be killed
pid_t HoldInChild(const fs::path& dir, LockMode mode) {
  int ready[2];
  if (pipe(ready) != 0) return -1;
  const pid_t child = fork();
  if (child == 0) {
    const RunLock lock(dir, mode);
    const char byte = 1;
    if (write(ready[1], &byte, 1) != 1) _exit(1);
    while (true) pause();
  }
  char byte = 0;
  if (child < 0 || read(ready[0], &byte, 1) != 1) return -1;
  close(ready[0]);
  close(ready[1]);
  return child;
}

TEST(RunLockTest, ReadersShareARunThatAWriterHoldsAlone) {
  const fs::path dir = FreshDir("readers");
  const pid_t reader = HoldInChild(dir, LockMode::kRead);
  ASSERT_GT(reader, 0);
  EXPECT_NO_THROW(RunLock second_reader(dir, LockMode::kRead));
  // the writer is refused, naming the reader (/proc/locks), not a PID a former writer left
  std::ofstream(dir / ".lock") << "1\n";  // in place: the same file the reader locks
  ExpectError([&] { RunLock writer(dir, LockMode::kWrite); },
              {dir.string() + ": in use by another process (pid " + std::to_string(reader) + ")"});
  kill(reader, SIGKILL);
  waitpid(reader, nullptr, 0);
  // a writer refuses readers
  const pid_t writer = HoldInChild(dir, LockMode::kWrite);
  ASSERT_GT(writer, 0);
  ExpectError([&] { RunLock refused(dir, LockMode::kRead); },
              {dir.string() + ": in use by another process (pid " + std::to_string(writer) + ")"});
  kill(writer, SIGKILL);
  waitpid(writer, nullptr, 0);
}

// a run on read-only storage (a read-only bind mount: root only) opens for reading, with or
// without a .lock file, and a writer gets the OS reason
TEST(RunLockTest, ReadersNeedNoWritableStorage) {
  const fs::path dir = FreshDir("read_only");
  fs::create_directories(dir / "with");
  fs::create_directories(dir / "without");
  { const RunLock made(dir / "with"); }
  fs::create_directories(dir / "mounted");
  const std::string mount = "mount --bind " + dir.string() + " " + (dir / "mounted").string() +
                            " 2>/dev/null && mount -o remount,bind,ro " +
                            (dir / "mounted").string() + " 2>/dev/null";
  if (std::system(mount.c_str()) != 0) {
    std::system(("umount " + (dir / "mounted").string() + " 2>/dev/null").c_str());
    GTEST_SKIP() << "cannot make a read-only bind mount here (needs root)";
  }
  EXPECT_NO_THROW(RunLock reader(dir / "mounted" / "with", LockMode::kRead));
  EXPECT_NO_THROW(RunLock reader(dir / "mounted" / "without", LockMode::kRead));
  EXPECT_FALSE(fs::exists(dir / "without" / ".lock"));
  ExpectError([&] { RunLock writer(dir / "mounted" / "without", LockMode::kWrite); },
              {"cannot open the run lock", "Read-only file system"});
  EXPECT_EQ(std::system(("umount " + (dir / "mounted").string()).c_str()), 0);
}

TEST(RunLockTest, MissingFolderNamesThePath) {
  ExpectError([] { RunLock lock("/nonexistent/cfgail_run"); },
              {"/nonexistent/cfgail_run/.lock", "No such file or directory"});
}

}  // namespace
}  // namespace cfgail
