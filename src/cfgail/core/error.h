// core: the project's error type, seeded random numbers, atomic file writes, SHA-256, the run
// lock, the progress line and small JSON helpers. Every module may include core; core includes
// nothing of the project.
#pragma once

#include <stdexcept>
#include <string>

namespace cfgail {

// Error thrown at every boundary (CLI, config, files, models). The message names the offending
// input and what was expected, e.g. "data/x/main_data.hdf5: episode_3/actions: expected shape
// [50, 4], got [49, 4]".
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace cfgail
