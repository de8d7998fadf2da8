// A run's start touches only what it writes: an unfinished start's marker does not make the
// user's files in the folder its own, a .lock of the user's is not taken over, and a failing
// start removes its own files and the folders it made while they are empty, never what another
// process wrote there meanwhile.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <thread>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"
#include "cfgail/run/trainer.h"
#include "tests/data/dataset_fixtures.h"
#include "tests/train/tiny_run.h"

namespace cfgail::train {
namespace {
using run::Trainer;
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) { return train::FreshDir("run_start_test", name); }

// the message of the Error that `create` throws ("" when it throws none)
template <typename F>
std::string ErrorOf(F&& create) {
  try {
    create();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(RunStartTest, AnUnfinishedStartsMarkerDoesNotTakeTheUsersFiles) {
  // a start killed before its first checkpoint, then the user's dataset written into the folder
  const fs::path run = FreshDir("unfinished") / "run";
  WriteFileAtomic(run / ".cfgail-starting", "a cfgail run being started\n");
  WriteFileAtomic(run / "checkpoint" / "ddpg.pt", "half");
  WriteFileAtomic(run / "data" / "notes.txt", "mine");
  const std::string error = ErrorOf([&] { Trainer::Create(TinyConfig("her"), run); });
  EXPECT_NE(error.find("not empty and not a cfgail run (no config.json; holds data)"),
            std::string::npos)
      << error;
  EXPECT_EQ(ReadFile(run / "data" / "notes.txt"), "mine");
  // without the user's files the unfinished start is cfgail's to continue
  fs::remove_all(run / "data");
  Trainer::Create(TinyConfig("her"), run);
  EXPECT_TRUE(fs::exists(run / "config.json"));
  EXPECT_FALSE(fs::exists(run / ".cfgail-starting"));
}

TEST(RunStartTest, AUsersLockFileIsNotTakenOver) {
  const fs::path run = FreshDir("lock") / "run";
  WriteFileAtomic(run / ".lock", "my notes\n");
  const std::string error = ErrorOf([&] { Trainer::Create(TinyConfig("her"), run); });
  EXPECT_NE(error.find("holds a .lock that is not a cfgail run lock"), std::string::npos) << error;
  EXPECT_EQ(ReadFile(run / ".lock"), "my notes\n");
}

TEST(RunStartTest, AFailingStartRemovesOnlyWhatItWrote) {
  // demos of 30-step episodes: refused after the start has made its folders and files. Another
  // process writes into those folders while the start runs; a start so quick that the writes
  // came after it is tried again (at most 5 times), so the test cannot pass by timing
  bool during_start = false;
  fs::path root, outer, run;
  std::string error;
  for (int attempt = 0; attempt < 5 && !during_start; ++attempt) {
    root = FreshDir("failing");
    data::DatasetInfo info = data::MakeInfo(10, "FetchReach");
    std::vector<data::Episode> short_episodes;
    for (int i = 0; i < 200; ++i) short_episodes.push_back(data::MakeEpisode(10, 30, i));
    data::WriteDataset(root / "short_demos", info, short_episodes);
    TrainConfig config = TinyConfig("goalgail");
    config.demos = (root / "short_demos").string();
    outer = root / "new";
    run = outer / "a" / "run";
    std::atomic<bool> written_during_start{false};
    std::thread other([&] {
      while (!fs::exists(run / ".cfgail-starting")) std::this_thread::yield();
      WriteFileAtomic(outer / "notes.txt", "mine");
      WriteFileAtomic(run / "theirs.txt", "mine");
      written_during_start = fs::exists(run / ".cfgail-starting");
    });
    error = ErrorOf([&] { Trainer::Create(config, run); });
    other.join();
    during_start = written_during_start;
  }
  ASSERT_TRUE(during_start) << "in 5 tries the start ended before the other files were written";
  // named as the user's dataset, not the run's demos/ (which the start had not written)
  EXPECT_NE(error.find((root / "short_demos").string() +
                       ": demo episodes must have 50 steps, episode_0 has 30"),
            std::string::npos)
      << error;
  EXPECT_EQ(ReadFile(outer / "notes.txt"), "mine");
  EXPECT_EQ(ReadFile(run / "theirs.txt"), "mine");
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(run)) left.push_back(entry.path().filename());
  EXPECT_EQ(left, std::vector<std::string>{"theirs.txt"});
}

}  // namespace
}  // namespace cfgail::train
