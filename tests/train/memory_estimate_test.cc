// The memory estimate of a run: each part follows its key, the method's own networks only, and a
// run that cannot fit is refused naming the key (under ulimit -v too).
#include "cfgail/train/memory_estimate.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <string>

#include "cfgail/core/error.h"
#include "tests/test_fixtures.h"

namespace cfgail::train {
namespace {

const AgentDims kPush{25, 3, 4};

std::map<std::string, double> PartsOf(const TrainConfig& c) {
  std::map<std::string, double> parts;
  for (const MemoryPart& p : EstimateMemory(c, kPush, 50)) parts[p.key] = p.bytes;
  return parts;
}

TEST(MemoryEstimateTest, EachPartFollowsItsKey) {
  TrainConfig c;
  const auto base = PartsOf(c);
  c.batch_size *= 2;
  c.buffer_episodes *= 2;
  c.discriminator.batch_size *= 2;
  c.scm.batch_size *= 2;
  const auto doubled = PartsOf(c);
  for (const char* key :
       {"batch_size", "buffer_episodes", "discriminator.batch_size", "scm.batch_size"}) {
    EXPECT_DOUBLE_EQ(doubled.at(key), 2 * base.at(key)) << key;
  }
  c.ddpg.hidden = {512, 512, 512};
  EXPECT_GT(PartsOf(c).at("ddpg.hidden"), 3.5 * base.at("ddpg.hidden"));
  // her builds no D and no SCM, goalgail no SCM
  c.method = Method::kHer;
  EXPECT_FALSE(PartsOf(c).count("discriminator.hidden"));
  EXPECT_FALSE(PartsOf(c).count("num_demos"));
  c.method = Method::kGoalGail;
  EXPECT_TRUE(PartsOf(c).count("discriminator.hidden"));
  EXPECT_FALSE(PartsOf(c).count("scm.hidden"));
}

TEST(MemoryEstimateTest, ThePeakHoldsOneBatchAtATime) {
  const std::vector<MemoryPart> parts = {{"", 1}, {"a", 10}, {"b", 100, true}, {"c", 50, true}};
  EXPECT_DOUBLE_EQ(PeakBytes(parts), 111);
}

TEST(MemoryEstimateTest, ARunThatCannotFitIsRefusedNamingTheKey) {
  TrainConfig c;
  EXPECT_NO_THROW(CheckMemory(c, kPush, 50));
  c.ddpg.hidden = {100000, 100000};
  ExpectError([&] { CheckMemory(c, kPush, 50); },
              {"ddpg.hidden=[100000,100000]: the run needs about ", " is available ("});
}

// the process's virtual size now, from /proc/self/status
double VmSizeBytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmSize:", 0) == 0) return std::stod(line.substr(7)) * 1024;
  }
  return 0;
}

// under ulimit -v of 1 GB beyond what the process has (in a child process), a batch of 2^20 rows
// (about 10 GB) is refused naming the limit
TEST(MemoryEstimateTest, TheAddressSpaceLimitCounts) {
  TrainConfig c;
  c.batch_size = 1 << 20;
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    struct rlimit limit;
    getrlimit(RLIMIT_AS, &limit);
    limit.rlim_cur = static_cast<rlim_t>(VmSizeBytes() + 1e9);
    setrlimit(RLIMIT_AS, &limit);
    std::string message = "accepted";
    try {
      CheckMemory(c, kPush, 50);
    } catch (const Error& e) {
      message = e.what();
    }
    if (write(pipe_fds[1], message.data(), message.size()) < 0) _exit(2);
    _exit(0);
  }
  close(pipe_fds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof(buffer))) > 0;) message.append(buffer, n);
  close(pipe_fds[0]);
  waitpid(child, nullptr, 0);
  EXPECT_NE(message.find("batch_size=1048576: the run needs about"), std::string::npos) << message;
  EXPECT_NE(message.find("(ulimit -v)"), std::string::npos) << message;
}

}  // namespace
}  // namespace cfgail::train
