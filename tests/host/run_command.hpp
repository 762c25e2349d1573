// Runs a command line as a user would, for the end-to-end tests of the obsctl executable.
#pragma once

#include <sys/wait.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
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

#ifdef OBSCTL_EXE
// The same through the executable's own path (suites that get it as $<TARGET_FILE:obsctl>).
inline Outcome obsctlExe(const std::string& args) {
  return runCommand(std::string(OBSCTL_EXE) + " " + args + " 2>&1");
}
#endif

// A fresh, empty folder for one test's files: TMPDIR/<suite>_<pid>/<name>, so parallel
// test processes never share one.
inline std::filesystem::path scratchDir(const std::string& suite, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (suite + "_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace obsctl::test
