// Files: atomic, durable writes (a temp sibling written, fsynced and renamed, then the folder
// fsynced) so that no reader and no crash ever leaves a partial file; folder promotion by one
// atomic exchange; clean-up of staging siblings left by dead processes; small read helpers. Every
// error names the path and the OS reason.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>

namespace cfgail {

// Writes `content` to `path` atomically and durably; creates the parent folder. On failure the
// temp file is removed and `path` is untouched.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& content);

// The same for bytes a library writes itself: `write` creates the file at the temp path it is
// given; the file is then fsynced and renamed to `path`.
void WriteFileAtomicWith(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temp)>& write);

// `text` with every mention of `staged` (or of a path below it) named at `target` instead.
std::string NamedAt(std::string text, const std::filesystem::path& staged,
                    const std::filesystem::path& target);
// Rethrows the exception being handled (call it in a catch block); an Error or filesystem_error
// that names `staged` becomes an Error naming `target`: an error while writing a staging name
// speaks of the user's path. Any other exception goes on unchanged.
[[noreturn]] void RethrowAt(const std::filesystem::path& staged,
                            const std::filesystem::path& target);

// Reads a whole file; throws Error naming the path when it is missing or unreadable.
std::string ReadFile(const std::filesystem::path& path);

// Hands the file's bytes to `consume` block by block; errors as ReadFile.
void ReadFileBlocks(const std::filesystem::path& path,
                    const std::function<void(const char* data, size_t size)>& consume);

// fsyncs a file or folder; throws Error naming the path and the OS reason.
void SyncPath(const std::filesystem::path& path);

// A staging sibling of `path`, `.<name>.tmp<pid>_<n>.<tag>` in the same folder (unique per
// process and call); names too long for NAME_MAX are shortened and given a hash. The tag (8 hex
// of a hash of the rest) marks the name as cfgail's: clean-up removes nothing without it. First
// removes the staging siblings of `path` that dead processes left (killed mid-write), so that
// every staged write cleans up after its predecessors.
std::filesystem::path TempSibling(const std::filesystem::path& path);
// The staging sibling of `path` that process `pid` names in its call `n` of TempSibling.
std::filesystem::path StagingSibling(const std::filesystem::path& path, pid_t pid, int n);

// Promotes `staged` to `target` atomically: a rename where `target` is absent, else one
// renameat2(RENAME_EXCHANGE) swap, after which the old copy (now at `staged`) is removed. At every
// instant one complete `target` exists. Refuses a `target` of another kind (file vs folder) and
// file systems without RENAME_EXCHANGE with an Error, leaving both in place. kRefuse: a `target`
// that exists (one that appeared since the caller checked) is an Error, and both stay as they are.
enum class IfTargetExists { kReplace, kRefuse };
void ReplaceWith(const std::filesystem::path& staged, const std::filesystem::path& target,
                 IfTargetExists if_exists = IfTargetExists::kReplace);

// Which staging siblings RemoveStaleStaging removes: those of dead processes (safe at any time),
// or all of them (only for the holder of the folder's RunLock, when no other writer can run).
enum class StagingScope { kDeadProcesses, kAll };

// Removes the TempSibling(target) entries in target's folder that `scope` selects; returns how
// many it removed. Nothing else is touched.
int RemoveStaleStaging(const std::filesystem::path& target,
                       StagingScope scope = StagingScope::kDeadProcesses);
// The same for the staging siblings of every target in `folder` (not below it).
int RemoveStaleStagingIn(const std::filesystem::path& folder,
                         StagingScope scope = StagingScope::kDeadProcesses);
// Whether `path` is named as a TempSibling (of any target), its cfgail tag included.
bool IsStagingSibling(const std::filesystem::path& path);

}  // namespace cfgail
