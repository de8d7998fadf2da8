#include "cfgail/core/files.h"

#include <gtest/gtest.h>

#include "cfgail/core/error.h"
#include "cfgail/core/json.h"

namespace cfgail {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cfgail_files_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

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
}

}  // namespace
}  // namespace cfgail
