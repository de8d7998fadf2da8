// RunLock: a second process is refused with the holder's PID; a dead holder does not block.
#include "cfgail/core/run_lock.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"

namespace cfgail {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfgail_run_lock_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// the message of the Error `action` throws, or "" when it throws none
std::string ErrorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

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
  const std::string refused = ErrorOf([&] { RunLock lock(dir); });
  EXPECT_NE(refused.find(dir.string()), std::string::npos) << refused;
  EXPECT_NE(refused.find("pid " + std::to_string(child)), std::string::npos) << refused;
  // a killed holder leaves the file but not the lock
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  {
    const RunLock lock(dir);
    EXPECT_EQ(ReadFile(dir / ".lock"), std::to_string(getpid()) + "\n");
    EXPECT_NE(ErrorOf([&] { RunLock again(dir); }).find("in use"), std::string::npos);
  }
  EXPECT_EQ(ErrorOf([&] { RunLock after_release(dir); }), "");
  close(ready[0]);
  close(ready[1]);
}

TEST(RunLockTest, MissingFolderNamesThePath) {
  const std::string message = ErrorOf([] { RunLock lock("/nonexistent/cfgail_run"); });
  EXPECT_NE(message.find("/nonexistent/cfgail_run/.lock"), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
}

}  // namespace
}  // namespace cfgail
