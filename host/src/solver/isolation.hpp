// Running a misbehaving C library in a child process. Internal to the solver module; the
// header is visible so that the tests can exercise crashes that no valid SDP triggers.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace obsctl::solver::detail {

struct IsolatedRun {
  bool exited = false;  // true: exitCode is valid; false: the child died by `signal`
  int exitCode = -1;
  int signal = 0;
  std::string output;   // everything the child wrote to its stdout
  std::string result;   // everything the child wrote to the result descriptor
  double seconds = 0.0; // wall clock from fork to reaping the child
};

// Exit codes the child itself uses when it cannot even start `body`; anything else is the
// body's (or the library's own exit()) code.
inline constexpr int kChildChdirFailed = 121;
inline constexpr int kChildRedirectFailed = 122;
inline constexpr int kChildBodyThrew = 123;

// Runs body(resultFd) in a fork()ed child whose working directory is a fresh private
// directory (mkdtemp, mode 0700) holding `files` (name, content), and whose stdout is a pipe
// drained by the parent. When forwardOutput, that output is copied to the parent's stderr as
// it arrives; otherwise it is only returned. The child ends with _exit() after body, and an
// exit() inside body is turned into _exit() with the same code, so the parent's atexit
// handlers, static destructors and stdio buffers never run twice. The directory is removed
// in every case. Throws std::system_error when the child cannot be started.
//
// Call it only where no other thread of the process is working: fork() copies whatever
// lock another thread holds at that instant (a malloc arena, the sanitizer's allocator, a
// library's mutex) into a child that can then never take it, and the child, which runs a
// whole solve rather than exec(), hangs. Parallel runs go through runIsolatedMany.
IsolatedRun runIsolated(const std::vector<std::pair<std::string, std::string>>& files,
                        const std::function<void(int resultFd)>& body, bool forwardOutput);

// Runs body(i, resultFd) for each i in [0, count), each in a child of its own as runIsolated
// does, at most `jobs` at a time, and returns the runs in index order. Parallel without
// threads: the calling thread forks every child and drains them all in one poll loop.
// onStart(i, finished) is called just before child i is forked, with the number of runs
// finished by then. If a child cannot be started, the
// children still running are killed and reaped before the std::system_error propagates.
std::vector<IsolatedRun> runIsolatedMany(std::size_t count, std::size_t jobs,
                                         const std::function<void(std::size_t index, int resultFd)>& body,
                                         const std::function<void(std::size_t index, std::size_t finished)>& onStart,
                                         bool forwardOutput);

// "exited with code 206 (...)" or "killed by signal 9 (Killed)", for messages.
std::string describeEnd(const IsolatedRun& run);

// write() until done; false on an error other than EINTR.
bool writeAll(int fd, const void* data, std::size_t size);

}  // namespace obsctl::solver::detail
