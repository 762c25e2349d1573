#include "solver/isolation.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <csignal>
#include <memory>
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

namespace {

// One child from fork to reaping. The destructor kills and reaps a child that was never
// reaped, so an exception between fork and waitpid leaves neither a zombie nor a runaway.
class Child {
 public:
  Child(const std::vector<std::pair<std::string, std::string>>& files, const std::function<void(int)>& body,
        bool forwardOutput)
      : forward_(forwardOutput) {
    for (const auto& [name, content] : files) {
      std::ofstream file(dir_.path() + "/" + name, std::ios::binary);
      file << content;
      if (!file) throw std::system_error(EIO, std::generic_category(), "writing " + name);
    }
    Pipe out = makePipe();
    Pipe result = makePipe();
    // Whatever the parent has buffered would otherwise be written a second time by the child.
    std::fflush(nullptr);
    start_ = std::chrono::steady_clock::now();
    pid_ = ::fork();
    if (pid_ < 0) throwErrno("fork");
    if (pid_ == 0) runChild(dir_.path(), out, result, body);
    out_ = std::move(out.read);
    result_ = std::move(result.read);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }

  // The descriptors still open, for poll().
  void addFds(std::vector<pollfd>& fds) const {
    if (out_.valid()) fds.push_back(pollfd{out_.get(), POLLIN, 0});
    if (result_.valid()) fds.push_back(pollfd{result_.get(), POLLIN, 0});
  }
  // Reads what poll() reported ready on one of this child's descriptors.
  void readReady(const pollfd& ready) {
    if (ready.revents == 0) return;
    const bool isOut = out_.valid() && ready.fd == out_.get();
    if (!isOut && !(result_.valid() && ready.fd == result_.get())) return;
    char buffer[4096];
    const ssize_t n = ::read(ready.fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) return;
    if (n <= 0) {
      (isOut ? out_ : result_).reset();
      return;
    }
    const std::size_t size = static_cast<std::size_t>(n);
    if (isOut) {
      run_.output.append(buffer, size);
      if (forward_) writeAll(STDERR_FILENO, buffer, size);
    } else {
      run_.result.append(buffer, size);
    }
  }
  // Both pipes are drained together: a child blocked on a full stdout pipe would never close
  // the result pipe, and the other way round. Done when the child has closed both.
  bool drained() const { return !out_.valid() && !result_.valid(); }

  IsolatedRun reap() {
    out_.reset();
    result_.reset();
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0) {
      if (errno != EINTR) throwErrno("waitpid");
    }
    pid_ = 0;
    run_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (WIFEXITED(status)) {
      run_.exited = true;
      run_.exitCode = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
      run_.signal = WTERMSIG(status);
    }
    return std::move(run_);
  }

 private:
  TempDir dir_;
  bool forward_;
  pid_t pid_ = 0;
  Fd out_;
  Fd result_;
  IsolatedRun run_;
  std::chrono::steady_clock::time_point start_;
};

// Waits for output from any of the children and reads it; a poll() error other than EINTR
// closes nothing and is left to the caller's next round, since each child is reaped anyway.
void pollOnce(std::vector<std::unique_ptr<Child>>& children) {
  std::vector<pollfd> fds;
  for (const auto& child : children) child->addFds(fds);
  if (fds.empty()) return;
  if (::poll(fds.data(), fds.size(), -1) < 0) {
    if (errno == EINTR) return;
    throwErrno("poll");
  }
  for (const pollfd& ready : fds)
    for (auto& child : children) child->readReady(ready);
}

}  // namespace

IsolatedRun runIsolated(const std::vector<std::pair<std::string, std::string>>& files,
                        const std::function<void(int resultFd)>& body, bool forwardOutput) {
  std::vector<std::unique_ptr<Child>> children;
  children.push_back(std::make_unique<Child>(files, body, forwardOutput));
  while (!children.front()->drained()) pollOnce(children);
  return children.front()->reap();
}

std::vector<IsolatedRun> runIsolatedMany(std::size_t count, std::size_t jobs,
                                         const std::function<void(std::size_t index, int resultFd)>& body,
                                         const std::function<void(std::size_t index, std::size_t finished)>& onStart,
                                         bool forwardOutput) {
  std::vector<IsolatedRun> runs(count);
  std::vector<std::unique_ptr<Child>> running;
  std::vector<std::size_t> indices;  // indices[k] is the index of running[k]
  std::size_t next = 0;
  std::size_t finished = 0;
  jobs = std::max<std::size_t>(jobs, 1);
  while (next < count || !running.empty()) {
    while (next < count && running.size() < jobs) {
      const std::size_t index = next++;
      if (onStart) onStart(index, finished);
      running.push_back(std::make_unique<Child>(
          std::vector<std::pair<std::string, std::string>>{}, [&body, index](int fd) { body(index, fd); },
          forwardOutput));
      indices.push_back(index);
    }
    pollOnce(running);
    for (std::size_t k = 0; k < running.size();) {
      if (!running[k]->drained()) {
        ++k;
        continue;
      }
      runs[indices[k]] = running[k]->reap();
      ++finished;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      indices.erase(indices.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  return runs;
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
