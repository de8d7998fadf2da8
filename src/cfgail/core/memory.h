// Memory: what this process may still allocate, from the machine and the limits set on it, and
// byte counts as people read them. Used before large allocations (a run's networks and buffers, a
// dataset's declared arrays) so that a size too large for the machine is one clear Error instead
// of an allocation failure part way through.
#pragma once

#include <cstdint>
#include <string>

namespace cfgail {

// The bytes this process may still allocate: the least of the kernel's MemAvailable, the room
// left under its cgroup's memory limit (v2 memory.max, v1 memory.limit_in_bytes) and under its
// address-space and data limits (ulimit -v, -d). `limit` names which one it is.
struct AvailableMemory {
  double bytes = 0.0;
  std::string limit;  // e.g. "MemAvailable", "the cgroup's memory.max", "ulimit -v"
};
AvailableMemory MemoryAvailable();

// "1.5 GB", "312 MB", "4 KB": decimal units, three significant digits at most.
std::string ShownBytes(double bytes);

}  // namespace cfgail
