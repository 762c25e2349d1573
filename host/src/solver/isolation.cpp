#include "solver/isolation.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <fcntl.h>
#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

namespace obsctl::solver::detail {
namespace {

[[noreturn]] void throwErrno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&& other) noexcept : fd_(other.release()) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = other.release();
    }
    return *this;
  }
  ~Fd() { reset(); }

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

struct Pipe {
  Fd read;
  Fd write;
};

Pipe makePipe() {
  int fds[2];
  // O_CLOEXEC: a thread of the parent that exec()s must not inherit the write end, or the
  // parent would never see end of file.
  if (::pipe2(fds, O_CLOEXEC) != 0) throwErrno("pipe2");
  return Pipe{Fd(fds[0]), Fd(fds[1])};
}

class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = (base != nullptr && *base != '\0') ? base : "/tmp";
    pattern += "/obsctl-csdp-XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) == nullptr) throwErrno("mkdtemp " + pattern);
    path_ = buffer.data();
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Registered in the child only: a library's exit() would otherwise run the parent's atexit
// handlers and static destructors (and, under ASan, the leak checker) in a half-copied
// process. Handlers run in reverse order of registration, so this one runs first.
void exitImmediately(int status, void* /*unused*/) {
  std::fflush(stdout);
  ::_exit(status);
}

[[noreturn]] void runChild(const std::string& dir, Pipe& out, Pipe& result,
                           const std::function<void(int)>& body) {
  ::on_exit(exitImmediately, nullptr);
  out.read.reset();
  result.read.reset();
  if (::chdir(dir.c_str()) != 0) ::_exit(kChildChdirFailed);
  if (out.write.get() != STDOUT_FILENO) {
    if (::dup2(out.write.get(), STDOUT_FILENO) < 0) ::_exit(kChildRedirectFailed);
    out.write.reset();
  }
  try {
    body(result.write.get());
  } catch (...) {
    std::fflush(stdout);
    ::_exit(kChildBodyThrew);
  }
  std::fflush(stdout);
  ::_exit(0);
}

}  // namespace

bool writeAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

IsolatedRun runIsolated(const std::vector<std::pair<std::string, std::string>>& files,
                        const std::function<void(int resultFd)>& body, bool forwardOutput) {
  TempDir dir;
  for (const auto& [name, content] : files) {
    std::ofstream file(dir.path() + "/" + name, std::ios::binary);
    file << content;
    if (!file) throw std::system_error(EIO, std::generic_category(), "writing " + name);
  }
  Pipe out = makePipe();
  Pipe result = makePipe();

  // Whatever the parent has buffered would otherwise be written a second time by the child.
  std::fflush(nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throwErrno("fork");
  if (pid == 0) runChild(dir.path(), out, result, body);

  out.write.reset();
  result.write.reset();

  IsolatedRun run;
  // Both pipes are drained together: a child blocked on a full stdout pipe would never
  // close the result pipe, and the other way round.
  char buffer[4096];
  while (out.read.valid() || result.read.valid()) {
    pollfd fds[2];
    nfds_t count = 0;
    if (out.read.valid()) fds[count++] = pollfd{out.read.get(), POLLIN, 0};
    if (result.read.valid()) fds[count++] = pollfd{result.read.get(), POLLIN, 0};
    if (::poll(fds, count, -1) < 0) {
      if (errno == EINTR) continue;
      break;  // the child is still reaped below; whatever arrived so far is kept
    }
    for (nfds_t i = 0; i < count; ++i) {
      if (fds[i].revents == 0) continue;
      const bool isOut = out.read.valid() && fds[i].fd == out.read.get();
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        (isOut ? out.read : result.read).reset();
        continue;
      }
      const std::size_t size = static_cast<std::size_t>(n);
      if (isOut) {
        run.output.append(buffer, size);
        if (forwardOutput) writeAll(STDERR_FILENO, buffer, size);
      } else {
        run.result.append(buffer, size);
      }
    }
  }
  out.read.reset();
  result.read.reset();

  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throwErrno("waitpid");
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFEXITED(status)) {
    run.exited = true;
    run.exitCode = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    run.signal = WTERMSIG(status);
  }
  return run;
}

std::string describeEnd(const IsolatedRun& run) {
  if (!run.exited) {
    const char* name = ::strsignal(run.signal);
    return "killed by signal " + std::to_string(run.signal) + " (" +
           (name != nullptr ? name : "unknown") + ")";
  }
  std::string text = "exited with code " + std::to_string(run.exitCode);
  switch (run.exitCode) {
    case kChildChdirFailed: return text + " (could not enter its private directory)";
    case kChildRedirectFailed: return text + " (could not redirect its stdout)";
    case kChildBodyThrew: return text + " (an exception escaped the solve)";
    default: return text;
  }
}

}  // namespace obsctl::solver::detail
