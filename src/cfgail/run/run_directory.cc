#include "cfgail/run/run_directory.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <random>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/files.h"

namespace cfgail::run {
namespace fs = std::filesystem;
namespace {

// the entries of dir, none when it does not exist
std::vector<fs::path> Entries(const fs::path& dir) {
  std::vector<fs::path> entries;
  std::error_code missing;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, missing)) {
    entries.push_back(e.path());
  }
  return entries;
}

// In a run directory from a start's first write until its config.json: the folder is cfgail's.
constexpr const char* kStartMarker = ".cfgail-starting";

// What a start writes into its run directory (with their staging siblings): all that a failed or
// unfinished start removes, so that nothing else in the folder is touched.
constexpr std::array<const char*, 7> kStartEntries = {
    kStartMarker, "checkpoint", "rewards", "demos", "progress.csv", "run.json", "config.json"};

bool IsStartEntry(const fs::path& name) {
  return IsStagingSibling(name) || std::find(kStartEntries.begin(), kStartEntries.end(),
                                             name.string()) != kStartEntries.end();
}

void RemoveWhatAStartWrites(const fs::path& run_dir) {
  std::error_code ignored;
  for (const char* name : kStartEntries) fs::remove_all(run_dir / name, ignored);
  RemoveStaleStagingIn(run_dir, StagingScope::kAll);
}

// A run goes only into a new or empty directory (nothing a user owns is touched), or over an
// unfinished start of cfgail's own (its marker file and no config.json: killed before its first
// checkpoint was complete); checked again once this process holds the directory's lock.
void CheckStartable(const fs::path& run_dir) {
  const fs::path marker = run_dir / kStartMarker;
  if (fs::exists(run_dir / "config.json")) {
    throw Error(run_dir.string() + ": already holds a run; continue it with --resume " +
                run_dir.string() + " or choose another --run");
  }
  // a start killed while writing its marker leaves only the marker's staging file
  RemoveStaleStaging(marker, StagingScope::kDeadProcesses);
  for (const fs::path& p : Entries(run_dir)) {
    if (p.filename() == ".lock" && !IsRunLockFile(p)) {
      throw Error(run_dir.string() +
                  ": holds a .lock that is not a cfgail run lock: choose a "
                  "new or empty --run directory");
    }
    // an unfinished start's own entries are its to remove, any other is the user's
    if (p.filename() != ".lock" && !(fs::exists(marker) && IsStartEntry(p.filename()))) {
      throw Error(run_dir.string() + ": not empty and not a cfgail run (no config.json; holds " +
                  p.filename().string() + "): choose a new or empty --run directory");
    }
  }
}

// the outermost folder that creating `run_dir` creates (run_dir itself if its parent exists)
fs::path OutermostNewFolder(const fs::path& run_dir) {
  fs::path created = run_dir;
  while (!created.parent_path().empty() && created.parent_path() != created &&
         !fs::exists(created.parent_path())) {
    created = created.parent_path();
  }
  return created;
}

}  // namespace

void StartRunDirectory(const fs::path& run_dir, const WriteFirstFiles& write) {
  const fs::path marker = run_dir / kStartMarker;
  CheckStartable(run_dir);
  const fs::path created = OutermostNewFolder(run_dir);  // removed again if the start fails
  const bool existed = fs::exists(run_dir);
  const bool lock_existed = fs::exists(run_dir / ".lock");
  fs::create_directories(run_dir);
  bool ours = false;  // this process holds the lock and has marked the folder
  try {
    auto lock = std::make_unique<RunLock>(run_dir);
    CheckStartable(run_dir);
    // an unfinished start's files go; the marker says the folder is this start's until config.json
    RemoveWhatAStartWrites(run_dir);
    WriteFileAtomic(marker, "a cfgail run being started (no config.json yet)\n");
    ours = true;
    write(std::move(lock));
    fs::remove(marker);
  } catch (...) {
    std::error_code ignored;
    if (ours) {
      RemoveWhatAStartWrites(run_dir);
      if (!lock_existed) fs::remove(run_dir / ".lock", ignored);
    }
    if (!existed && ours) {
      for (fs::path p = run_dir; fs::remove(p, ignored) && p != created; p = p.parent_path()) {
      }
    }
    throw;
  }
}

void CheckIsRun(const fs::path& run_dir) {
  if (!fs::exists(run_dir / "config.json")) {
    throw Error(run_dir.string() + ": not a cfgail run (no config.json)");
  }
}

std::unique_ptr<RunLock> LockRun(const fs::path& run_dir, LockMode mode) {
  auto lock = std::make_unique<RunLock>(run_dir, mode);
  // staging left by a killed process of this run (a writer holds the lock alone: no other
  // writes; a reader leaves the run as it is)
  if (mode == LockMode::kWrite) {
    RemoveStaleStagingIn(run_dir, StagingScope::kAll);
    RemoveStaleStagingIn(run_dir / "rewards", StagingScope::kAll);
  }
  return lock;
}

std::string NewRunId() {
  std::random_device entropy;
  char text[17];
  std::snprintf(text, sizeof(text), "%08x%08x", entropy(), entropy());
  return text;
}

}  // namespace cfgail::run
