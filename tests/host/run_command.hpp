// Runs a command line as a user would, for the end-to-end tests of the obsctl executable.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace obsctl::test {

struct Outcome {
  int code = -1;       // the exit code; -1 when the command did not exit normally
  std::string output;  // what it wrote to stdout (and stderr when the line redirects it)
};

inline Outcome runCommand(const std::string& commandLine) {
  Outcome r;
  FILE* pipe = ::popen(commandLine.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) r.output += buf.data();
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef OBSCTL_BINARY_DIR
// obsctl from this build with the given arguments, stderr merged into the output.
inline Outcome obsctl(const std::string& args) {
  return runCommand(std::string(OBSCTL_BINARY_DIR "/obsctl ") + args + " 2>&1");
}
#endif

}  // namespace obsctl::test
