// Shared by the tests of core and data: fresh folders and their listings, expected errors, and a
// small tmpfs for full disks.
#pragma once

#include <gtest/gtest.h>
#include <sys/mount.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "cfgail/core/error.h"

namespace cfgail {

// an empty folder `name` under the system temp folder
inline std::filesystem::path FreshTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// expects `action` to throw Error whose message holds every one of `parts`
inline void ExpectError(const std::function<void()>& action,
                        std::initializer_list<std::string> parts) {
  try {
    action();
    ADD_FAILURE() << "expected cfgail::Error";
  } catch (const Error& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "message '" << e.what() << "' lacks '" << part << "'";
    }
  }
}

// the names in `dir`, sorted
inline std::vector<std::string> Names(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// A 64 KiB tmpfs mounted on a fresh folder for the object's lifetime. Mounting needs root (or
// CAP_SYS_ADMIN); tests skip when mounted() is false.
class SmallTmpfs {
 public:
  explicit SmallTmpfs(const std::string& name)
      : dir_(std::filesystem::temp_directory_path() / ("cfgail_tmpfs_" + name)) {
    FreshTempDir(dir_.filename());
    mounted_ = mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=64k") == 0;
  }
  ~SmallTmpfs() {
    if (mounted_) umount(dir_.c_str());
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  SmallTmpfs(const SmallTmpfs&) = delete;
  SmallTmpfs& operator=(const SmallTmpfs&) = delete;
  bool mounted() const { return mounted_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  bool mounted_ = false;
};

}  // namespace cfgail
