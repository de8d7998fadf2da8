// Runs the cfgail binary (CFGAIL_BINARY, set by the test's CMake target) from the CLI tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace cfgail {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr together
};

// `cfgail <args>` through the shell; its exit code and output.
inline Result RunCli(const std::string& args) {
  const std::string command = std::string(CFGAIL_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) output.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), output};
}

}  // namespace cfgail
