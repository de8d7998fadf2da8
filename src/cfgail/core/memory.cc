#include "cfgail/core/memory.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

namespace cfgail {
namespace {

using Bytes = std::optional<double>;

// the number after `key` in a "Key:   123 kB" file (/proc/meminfo, /proc/self/status), in bytes
Bytes KilobytesField(const char* file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) != 0) continue;
    std::istringstream rest(line.substr(key.size() + 1));
    double kb = 0;
    if (rest >> kb) return kb * 1024.0;
  }
  return std::nullopt;
}

// the first number in `file`: none where it is absent, unreadable or "max"
Bytes NumberIn(const std::string& file) {
  std::ifstream in(file);
  double value = 0;
  if (!(in >> value)) return std::nullopt;
  return value;
}

// the room under this process's cgroup memory limit, if it has one
Bytes CgroupRoom() {
  // v2: "0::/some/path" in /proc/self/cgroup, its files under /sys/fs/cgroup/some/path
  std::ifstream cgroups("/proc/self/cgroup");
  std::string line;
  while (std::getline(cgroups, line)) {
    if (line.rfind("0::", 0) != 0) continue;
    const std::string dir = "/sys/fs/cgroup" + line.substr(3);
    const Bytes max = NumberIn(dir + "/memory.max"), used = NumberIn(dir + "/memory.current");
    if (max && used) return *max - *used;
  }
  // v1 (no limit reads as a huge number)
  const Bytes limit = NumberIn("/sys/fs/cgroup/memory/memory.limit_in_bytes");
  const Bytes usage = NumberIn("/sys/fs/cgroup/memory/memory.usage_in_bytes");
  if (limit && usage && *limit < 1e18) return *limit - *usage;
  return std::nullopt;
}

// the room under a resource limit (ulimit), given what the process uses of it, if it has one
Bytes RlimitRoom(int resource, Bytes used) {
  struct rlimit limit;
  if (getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY || !used) {
    return std::nullopt;
  }
  return static_cast<double>(limit.rlim_cur) - *used;
}

}  // namespace

AvailableMemory MemoryAvailable() {
  AvailableMemory least{std::numeric_limits<double>::infinity(), "no limit known"};
  const auto consider = [&least](Bytes room, const char* name) {
    if (room && std::max(*room, 0.0) < least.bytes) least = {std::max(*room, 0.0), name};
  };
  consider(KilobytesField("/proc/meminfo", "MemAvailable"), "the machine's MemAvailable");
  consider(CgroupRoom(), "the cgroup's memory limit");
  consider(RlimitRoom(RLIMIT_AS, KilobytesField("/proc/self/status", "VmSize")), "ulimit -v");
  consider(RlimitRoom(RLIMIT_DATA, KilobytesField("/proc/self/status", "VmData")), "ulimit -d");
  return least;
}

std::string ShownBytes(double bytes) {
  const char* units[] = {"bytes", "KB", "MB", "GB", "TB", "PB"};
  int unit = 0;
  while (bytes >= 1000.0 && unit < 5) {
    bytes /= 1000.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof(text),
                unit == 0    ? "%.0f %s"
                : bytes < 10 ? "%.2g %s"
                             : "%.3g %s",
                bytes, units[unit]);
  return text;
}

}  // namespace cfgail
