#include "cfgail/core/files.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"
#include "tests/test_fixtures.h"

namespace cfgail {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) { return FreshTempDir("cfgail_files_test_" + name); }

TEST(FilesTest, AtomicWriteLeavesOnlyTheTarget) {
  const fs::path dir = FreshDir("atomic");
  WriteFileAtomic(dir / "a" / "b.txt", "hello");
  EXPECT_EQ(ReadFile(dir / "a" / "b.txt"), "hello");
  WriteFileAtomic(dir / "a" / "b.txt", "again");
  EXPECT_EQ(ReadFile(dir / "a" / "b.txt"), "again");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir / "a")) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1);
}

TEST(FilesTest, WriteErrorsNameThePathAndTheReason) {
  const fs::path dir = FreshDir("write_error");
  WriteFileAtomic(dir / "file", "a file");
  ExpectError([&] { WriteFileAtomic(dir / "file" / "x.txt", "x"); }, {"file", "Not a directory"});
  ExpectError([&] { WriteFileAtomic(dir, "x"); }, {dir.string(), "Is a directory"});
  EXPECT_EQ(Names(dir), std::vector<std::string>{"file"});
}

TEST(FilesTest, FullDiskIsAnErrorAndLeavesNoTempFile) {
  const SmallTmpfs disk("files_test");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs (needs root)";
  WriteFileAtomic(disk.dir() / "kept", "old");
  ExpectError([&] { WriteFileAtomic(disk.dir() / "big", std::string(256 * 1024, 'x')); },
              {"big", "No space left on device"});
  ExpectError([&] { WriteFileAtomic(disk.dir() / "kept", std::string(256 * 1024, 'x')); },
              {"kept", "No space left on device"});
  EXPECT_EQ(Names(disk.dir()), std::vector<std::string>{"kept"});
  EXPECT_EQ(ReadFile(disk.dir() / "kept"), "old");
}

// a library's write to the staging name fails: the error names the user's path, not the staging
TEST(FilesTest, ErrorsWhileStagingNameTheTarget) {
  const fs::path dir = FreshDir("staging_names");
  const fs::path target = dir / "video.mp4";
  ExpectError(
      [&] {
        WriteFileAtomicWith(target, [](const fs::path& temp) {
          throw Error(temp.string() + ": write failed (No space left on device)");
        });
      },
      {target.string() + ": write failed (No space left on device)"});
  ExpectError(
      [&] {
        // a filesystem_error naming the staging file
        WriteFileAtomicWith(target, [](const fs::path& temp) { (void)fs::file_size(temp); });
      },
      {"[" + target.string() + "]", "No such file"});
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_EQ(NamedAt("a/.x.tmp1_0.ab/f: b, a/.x.tmp1_0.ab again", "a/.x.tmp1_0.ab", "a/x"),
            "a/x/f: b, a/x again");
}

TEST(FilesTest, LongNamesFitTheirTempSiblings) {
  const fs::path dir = FreshDir("long_name");
  const std::string name(243, 'n');
  EXPECT_LE(TempSibling(dir / std::string(255, 'n')).filename().string().size(), 255u);
  WriteFileAtomic(dir / name, "long");
  EXPECT_EQ(ReadFile(dir / name), "long");
  EXPECT_EQ(Names(dir), std::vector<std::string>{name});
}

TEST(FilesTest, MissingFileNamesThePath) {
  try {
    ReadFile("/nonexistent/cfgail/x.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cfgail/x.json"), std::string::npos);
  }
}

TEST(FilesTest, JsonErrorsNameFileAndKey) {
  const fs::path dir = FreshDir("json");
  WriteFileAtomic(dir / "bad.json", "{ not json");
  EXPECT_THROW(ReadJsonFile(dir / "bad.json"), Error);
  Json j = {{"a", 1}};
  EXPECT_EQ(JsonGet<int>(j, "a", "cfg"), 1);
  try {
    JsonGet<int>(j, "b", "cfg.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos);
  }
  EXPECT_THROW(JsonGet<std::string>(j, "a", "cfg.json"), Error);
}

TEST(FilesTest, ReplaceWithSwapsFolders) {
  const fs::path dir = FreshDir("replace");
  fs::create_directories(dir / "staged");
  WriteFileAtomic(dir / "staged" / "x", "new");
  fs::create_directories(dir / "target");
  WriteFileAtomic(dir / "target" / "y", "old");
  ReplaceWith(dir / "staged", dir / "target");
  EXPECT_TRUE(fs::exists(dir / "target" / "x"));
  EXPECT_FALSE(fs::exists(dir / "target" / "y"));
  EXPECT_FALSE(fs::exists(dir / "staged"));
  EXPECT_EQ(Names(dir), std::vector<std::string>{"target"});
  // into an absent target
  fs::create_directories(dir / "staged2");
  ReplaceWith(dir / "staged2", dir / "sub" / "fresh");
  EXPECT_EQ(Names(dir / "sub"), std::vector<std::string>{"fresh"});
}

TEST(FilesTest, ReplaceWithRefusesAnotherKind) {
  const fs::path dir = FreshDir("replace_kind");
  fs::create_directories(dir / "staged");
  WriteFileAtomic(dir / "target", "a file, not a folder");
  ExpectError([&] { ReplaceWith(dir / "staged", dir / "target"); },
              {"target", "is a file, expected a folder"});
  EXPECT_EQ(ReadFile(dir / "target"), "a file, not a folder");
  EXPECT_TRUE(fs::is_directory(dir / "staged"));
}

// a folder holding files "a" and "b" with `version`, at `path` (no fsync: speed matters here)
void MakeVersion(const fs::path& path, int version) {
  fs::create_directories(path);
  std::ofstream(path / "a") << version;
  std::ofstream(path / "b") << version;
}

TEST(FilesTest, ReplaceWithKeepsOneCompleteTargetAtEveryInstant) {
  // a child replaces the target over and over until killed (on tmpfs where there is one, so that
  // fsync is cheap and the replacements many); the parent watches it for a second
  const fs::path shm = "/dev/shm";
  const fs::path dir =
      fs::is_directory(shm) ? shm / "cfgail_files_test_instant" : FreshDir("instant");
  fs::remove_all(dir);
  MakeVersion(dir / "target", 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      for (int version = 1;; ++version) {
        const fs::path staged = TempSibling(dir / "target");
        MakeVersion(staged, version);
        ReplaceWith(staged, dir / "target");
      }
    } catch (...) {
      _exit(1);
    }
  }
  int misses = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < end) {
    misses += access((dir / "target" / "b").c_str(), F_OK) != 0;
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status)) << "the replacing child failed";
  EXPECT_EQ(misses, 0);
  // after the kill: a complete target, and the child's staging is stale and removable
  EXPECT_NE(ReadFile(dir / "target" / "a"), "0");
  EXPECT_EQ(ReadFile(dir / "target" / "a"), ReadFile(dir / "target" / "b"));
  RemoveStaleStaging(dir / "target");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"target"});
  fs::remove_all(dir);
}

TEST(FilesTest, RemoveStaleStagingRemovesOnlyStagingOfDeadProcesses) {
  const fs::path dir = FreshDir("stale");
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const auto staging = [&](const std::string& target, pid_t pid, int n) {
    return StagingSibling(dir / target, pid, n).filename().string();
  };
  // a user's names of the staging pattern without cfgail's tag are never staging
  const std::string untagged = ".x.tmp" + std::to_string(dead) + "_3";
  // (x first: its own staged write removes x's dead staging, as every staged write does)
  const std::vector<std::string> entries = {
      "x",      staging("x", dead, 0),  staging("x", getpid(), 1), ".x.tmpfoo",
      untagged, untagged + ".0badc0de", staging("y", dead, 0)};
  for (const std::string& name : entries) {
    WriteFileAtomic(dir / name, "entry");
  }
  fs::create_directories(dir / staging("x", dead, 2) / "data");
  EXPECT_EQ(RemoveStaleStaging(dir / "x"), 2);
  std::vector<std::string> kept = {".x.tmpfoo", untagged, untagged + ".0badc0de", "x"};
  std::sort(kept.begin(), kept.end());
  std::vector<std::string> expected = kept;
  expected.push_back(staging("x", getpid(), 1));
  expected.push_back(staging("y", dead, 0));
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(Names(dir), expected);
  EXPECT_EQ(RemoveStaleStaging(dir / "x", StagingScope::kAll), 1);
  // the whole folder's: every target's staging
  EXPECT_EQ(RemoveStaleStagingIn(dir, StagingScope::kAll), 1);
  EXPECT_EQ(Names(dir), kept);
  // long names: the hashed staging name is recognised too
  const fs::path long_target = dir / std::string(250, 'l');
  fs::create_directories(TempSibling(long_target));
  EXPECT_EQ(RemoveStaleStaging(long_target, StagingScope::kAll), 1);
}

TEST(FilesTest, EveryStagedWriteRemovesADeadWritersStagingOfItsTarget) {
  const fs::path dir = FreshDir("dead_writer");
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  // a killed eval's staged eval_rewards.csv, a killed render's staged frames folder
  WriteFileAtomic(StagingSibling(dir / "eval_rewards.csv", dead, 0), "half");
  fs::create_directories(StagingSibling(dir / "frames", dead, 4));
  WriteFileAtomic(dir / "eval_rewards.csv", "whole");
  fs::create_directories(TempSibling(dir / "frames"));
  std::vector<std::string> names = Names(dir);
  EXPECT_EQ(names.size(), 2u);
  EXPECT_EQ(std::count(names.begin(), names.end(), "eval_rewards.csv"), 1);
  EXPECT_EQ(std::count(names.begin(), names.end(),
                       StagingSibling(dir / "frames", dead, 4).filename().string()),
            0);
  fs::remove_all(dir);
}

TEST(FilesTest, ReplaceWithRefuseKeepsATargetThatAppeared) {
  const fs::path dir = FreshDir("refuse");
  fs::create_directories(dir / "staged");
  WriteFileAtomic(dir / "staged" / "a", "new");
  fs::create_directories(dir / "target");
  WriteFileAtomic(dir / "target" / "notes.txt", "mine");
  EXPECT_THROW(
      {
        try {
          ReplaceWith(dir / "staged", dir / "target", IfTargetExists::kRefuse);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("target: appeared while this was being written"),
                    std::string::npos)
              << e.what();
          throw;
        }
      },
      Error);
  EXPECT_EQ(ReadFile(dir / "target" / "notes.txt"), "mine");
  EXPECT_EQ(ReadFile(dir / "staged" / "a"), "new");
  ReplaceWith(dir / "staged", dir / "fresh", IfTargetExists::kRefuse);
  EXPECT_EQ(ReadFile(dir / "fresh" / "a"), "new");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cfgail
