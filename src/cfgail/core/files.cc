#include "cfgail/core/files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "cfgail/core/error.h"
#include "cfgail/core/sha256.h"

namespace cfgail {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void ThrowOs(const fs::path& path, const std::string& what, int error) {
  throw Error(path.string() + ": " + what + " (" + std::strerror(error) + ")");
}

fs::path FolderOf(const fs::path& path) {
  return path.parent_path().empty() ? fs::path(".") : path.parent_path();
}

void CreateParent(const fs::path& path) {
  if (path.parent_path().empty()) return;
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  if (error) ThrowOs(path.parent_path(), "cannot create folder", error.value());
}

// creates `temp` and writes all of `content`, retrying interrupted and partial writes; errors
// name `shown`, the file's final place
void WriteNewFile(const fs::path& temp, const std::string& content, const fs::path& shown) {
  const int fd = open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) ThrowOs(shown, "cannot create", errno);
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      close(fd);
      ThrowOs(shown, "write failed", error);
    }
    written += static_cast<size_t>(n);
  }
  if (close(fd) != 0) ThrowOs(shown, "write failed at close", errno);
}

// the prefix of every staging sibling of `target`: ".<name>.tmp", a long name cut and hashed
std::string StagingPrefix(const fs::path& target) {
  constexpr size_t kKeptChars = 200;  // + hash, pid and counter stays under NAME_MAX (255)
  std::string name = target.filename().string();
  if (name.size() > kKeptChars)
    name = name.substr(0, kKeptChars) + "~" + Sha256Hex(name).substr(0, 12);
  return "." + name + ".tmp";
}

// the tag that marks a staging name as cfgail's: 8 hex of the SHA-256 of the rest of the name
std::string StagingTag(const std::string& untagged) {
  return Sha256Hex("cfgail staging " + untagged).substr(0, 8);
}

// the pid in "<prefix><pid>_<n>.<tag>" with the tag of the rest, or -1 when `name` is not a
// staging sibling of cfgail's (a user's ".x.tmp5_3" carries no valid tag)
pid_t StagingPid(const std::string& name, const std::string& prefix) {
  if (name.compare(0, prefix.size(), prefix) != 0) return -1;
  const size_t dot = name.rfind('.');
  if (dot == std::string::npos || dot < prefix.size() ||
      name.substr(dot + 1) != StagingTag(name.substr(0, dot))) {
    return -1;
  }
  const std::string rest = name.substr(prefix.size(), dot - prefix.size());
  const size_t underscore = rest.find('_');
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() < 10 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (underscore == std::string::npos || !digits(rest.substr(0, underscore)) ||
      !digits(rest.substr(underscore + 1))) {
    return -1;
  }
  return static_cast<pid_t>(std::stol(rest.substr(0, underscore)));
}

bool ProcessAlive(pid_t pid) { return pid > 0 && (kill(pid, 0) == 0 || errno == EPERM); }

// "file" or "folder" (or "link", "other") as lstat sees `path`
std::string KindOf(const fs::path& path) {
  struct stat info;
  if (lstat(path.c_str(), &info) != 0) ThrowOs(path, "cannot stat", errno);
  if (S_ISREG(info.st_mode)) return "file";
  if (S_ISDIR(info.st_mode)) return "folder";
  return S_ISLNK(info.st_mode) ? "symbolic link" : "special file";
}

// swaps an existing `target` with `staged` in one step, then removes the old copy
void ExchangeInto(const fs::path& staged, const fs::path& target) {
  const std::string staged_kind = KindOf(staged);
  const std::string target_kind = KindOf(target);
  if (staged_kind != target_kind) {
    throw Error(target.string() + ": exists and is a " + target_kind + ", expected a " +
                staged_kind + "; not replaced");
  }
  if (renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
    const int error = errno;
    if (error == EINVAL || error == ENOSYS) {
      ThrowOs(target, "cannot replace atomically, the file system lacks renameat2 RENAME_EXCHANGE",
              error);
    }
    ThrowOs(target, "cannot replace with its new copy", error);
  }
  SyncPath(FolderOf(target));
  std::error_code ignored;
  fs::remove_all(staged, ignored);
}

// the staging prefix of any name ".<name>.tmp<pid>_<n>.<tag>" (up to its last ".tmp"), or ""
std::string AnyStagingPrefix(const std::string& name) {
  const size_t at = name.rfind(".tmp");
  return name.size() > 1 && name[0] == '.' && at != std::string::npos && at > 0
             ? name.substr(0, at + 4)
             : std::string();
}

// the removal of the staging entries of `folder` whose name passes `prefix_of` (which gives the
// staging prefix a name would have, or "" for none) and whose process `scope` selects
int RemoveStagingWhere(const fs::path& folder, StagingScope scope,
                       const std::function<std::string(const std::string&)>& prefix_of) {
  // collect first: removing while iterating may skip entries
  std::vector<fs::path> stale;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    const std::string prefix = prefix_of(name);
    const pid_t pid = prefix.empty() ? -1 : StagingPid(name, prefix);
    if (pid < 0) continue;
    if (scope == StagingScope::kAll || !ProcessAlive(pid)) stale.push_back(it->path());
  }
  int removed = 0;
  for (const fs::path& path : stale) removed += fs::remove_all(path, error) > 0 ? 1 : 0;
  return removed;
}

}  // namespace

fs::path StagingSibling(const fs::path& path, pid_t pid, int n) {
  const std::string untagged = StagingPrefix(path) + std::to_string(pid) + "_" + std::to_string(n);
  return path.parent_path() / (untagged + "." + StagingTag(untagged));
}

fs::path TempSibling(const fs::path& path) {
  static std::atomic<int> counter{0};
  // one clean-up rule for every staged write: a dead process's staging of this target goes
  RemoveStaleStaging(path, StagingScope::kDeadProcesses);
  return StagingSibling(path, getpid(), counter++);
}

void SyncPath(const fs::path& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) ThrowOs(path, "cannot open to sync", errno);
  const int result = fsync(fd);
  const int error = errno;
  close(fd);
  if (result != 0) ThrowOs(path, "fsync failed", error);
}

std::string NamedAt(std::string text, const fs::path& staged, const fs::path& target) {
  const std::string from = staged.string(), to = target.string();
  for (size_t at = text.find(from); !from.empty() && at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

void RethrowAt(const fs::path& staged, const fs::path& target) {
  try {
    throw;
  } catch (const Error& e) {
    throw Error(NamedAt(e.what(), staged, target));
  } catch (const fs::filesystem_error& e) {
    const std::string text = e.what();
    if (text.find(staged.string()) == std::string::npos) throw;
    throw Error(NamedAt(text, staged, target));
  }
}

void WriteFileAtomicWith(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  CreateParent(path);
  const fs::path temp = TempSibling(path);
  try {
    write(temp);
    SyncPath(temp);
    if (std::rename(temp.c_str(), path.c_str()) != 0)
      ThrowOs(path, "cannot rename into place", errno);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    RethrowAt(temp, path);
  }
  SyncPath(FolderOf(path));
}

void WriteFileAtomic(const fs::path& path, const std::string& content) {
  WriteFileAtomicWith(path, [&](const fs::path& temp) { WriteNewFile(temp, content, path); });
}

void ReadFileBlocks(const fs::path& path,
                    const std::function<void(const char* data, size_t size)>& consume) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) ThrowOs(path, "cannot open", errno);
  std::array<char, 1 << 16> buffer;
  while (true) {
    const ssize_t n = read(fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      close(fd);
      ThrowOs(path, "read failed", error);
    }
    if (n == 0) break;
    consume(buffer.data(), static_cast<size_t>(n));
  }
  close(fd);
}

std::string ReadFile(const fs::path& path) {
  std::string text;
  ReadFileBlocks(path, [&](const char* data, size_t size) { text.append(data, size); });
  return text;
}

void ReplaceWith(const fs::path& staged, const fs::path& target, IfTargetExists if_exists) {
  CreateParent(target);
  // an absent target: a plain move that never overwrites (a rename where the flag is unknown)
  if (renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) == 0) {
    SyncPath(FolderOf(target));
    return;
  }
  const int error = errno;
  std::error_code ignored;
  const bool target_exists = fs::exists(fs::symlink_status(target, ignored));
  if (error == EINVAL && !target_exists) {
    if (std::rename(staged.c_str(), target.c_str()) != 0)
      ThrowOs(target, "cannot move into place", errno);
    SyncPath(FolderOf(target));
    return;
  }
  if (error != EEXIST && error != EINVAL)
    ThrowOs(target, "cannot move " + staged.string() + " into place", error);
  if (if_exists == IfTargetExists::kRefuse) {
    throw Error(target.string() + ": appeared while this was being written; not replaced");
  }
  ExchangeInto(staged, target);
}

int RemoveStaleStaging(const fs::path& target, StagingScope scope) {
  const std::string prefix = StagingPrefix(target);
  return RemoveStagingWhere(FolderOf(target), scope, [&](const std::string&) { return prefix; });
}

int RemoveStaleStagingIn(const fs::path& folder, StagingScope scope) {
  return RemoveStagingWhere(folder, scope, AnyStagingPrefix);
}

bool IsStagingSibling(const fs::path& path) {
  const std::string name = path.filename().string();
  const std::string prefix = AnyStagingPrefix(name);
  return !prefix.empty() && StagingPid(name, prefix) >= 0;
}

}  // namespace cfgail
