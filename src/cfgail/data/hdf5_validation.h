// Internal to data: a validation pass over an untrusted HDF5 file in a forked child process.
// libhdf5 1.10 parses the metadata of a file without checksums unguarded, and some damaged files
// crash it (heap overflows, SIGSEGV) before any check of ours can run. The child runs the same
// reading code the parent will, on the same bytes in memory, and _exits; a crash or a hang in
// there becomes one clear Error in the parent, which then reads the file itself only when the
// child came through (a clean Error of the reader included: the parent reproduces it).
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace cfgail::data {

// Runs `walk` in a forked child with stdout and stderr on /dev/null, killed after `timeout`.
// Throws Error "<file>: corrupt HDF5 file (validation crashed with signal N)" (or "... exited
// with code N", "... timed out after N s") unless the child returns or throws normally. `walk`
// must touch only memory and libhdf5: no LibTorch, no threads, no files written.
void ValidateInChild(const std::string& file, const std::function<void()>& walk,
                     std::chrono::milliseconds timeout);

}  // namespace cfgail::data
