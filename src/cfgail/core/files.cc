#include "cfgail/core/files.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "cfgail/core/error.h"

namespace cfgail {
namespace fs = std::filesystem;

fs::path TempSibling(const fs::path& path) {
  static std::atomic<int> counter{0};
  return path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(getpid()) +
                               "_" + std::to_string(counter++));
}

void WriteFileAtomic(const fs::path& path, const std::string& content) {
  if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
  const fs::path temp = TempSibling(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path.string() + ": cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(temp);
      throw Error(path.string() + ": write failed");
    }
  }
  fs::rename(temp, path);
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void ReplaceWith(const fs::path& staged, const fs::path& target) {
  // rename over an existing folder fails, so move the old one aside first
  if (fs::exists(target)) {
    const fs::path old = TempSibling(target);
    fs::rename(target, old);
    fs::rename(staged, target);
    fs::remove_all(old);
  } else {
    if (!target.parent_path().empty()) fs::create_directories(target.parent_path());
    fs::rename(staged, target);
  }
}

}  // namespace cfgail
