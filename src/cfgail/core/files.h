// Files: atomic writes (temp file in the same folder, then rename) so that no reader ever sees a
// partial file, and small read helpers that name the file in their errors.
#pragma once

#include <filesystem>
#include <string>

namespace cfgail {

// Writes `content` to `path` atomically; creates the parent folder.
void WriteFileAtomic(const std::filesystem::path& path, const std::string& content);

// Reads a whole file; throws Error naming the path when it is missing or unreadable.
std::string ReadFile(const std::filesystem::path& path);

// A temporary sibling path for `path` (same folder, unique suffix), for write-then-rename.
std::filesystem::path TempSibling(const std::filesystem::path& path);

// Replaces `target` (a file or folder) by `staged` with a rename; removes an old `target` first.
void ReplaceWith(const std::filesystem::path& staged, const std::filesystem::path& target);

}  // namespace cfgail
