#include "demo/gnuplot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

namespace obsctl::demo {

namespace fs = std::filesystem;

namespace {

// Exit status of `program args...` run in dir with stdout (and, unless keepStderr, stderr)
// sent to /dev/null; -1 when it could not be started.
int spawn(const std::string& program, const std::vector<std::string>& args, const std::string& dir, bool keepStderr) {
  std::vector<char*> argv;
  std::vector<std::string> all{program};
  all.insert(all.end(), args.begin(), args.end());
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (!dir.empty() && ::chdir(dir.c_str()) != 0) ::_exit(127);
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null != nullptr) {
      ::dup2(::fileno(null), STDOUT_FILENO);
      if (!keepStderr) ::dup2(::fileno(null), STDERR_FILENO);
    }
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::optional<Gnuplot> findGnuplot() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    if (d.empty()) continue;
    const fs::path candidate = fs::path(d) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) != 0) continue;
    Gnuplot g;
    g.program = fs::absolute(candidate).string();
    g.terminal = spawn(g.program, {"-e", "set terminal pngcairo"}, {}, false) == 0 ? "pngcairo" : "png";
    return g;
  }
  return std::nullopt;
}

void runGnuplot(const Gnuplot& gnuplot, const std::string& dir, const std::string& script, const std::string& png) {
  const std::string tmp = "." + png + ".tmp";
  const fs::path tmpPath = fs::path(dir) / tmp;
  std::error_code ec;
  fs::remove(tmpPath, ec);
  const int code = spawn(gnuplot.program, {"-e", "set output '" + tmp + "'", script}, dir, true);
  if (code != 0) {
    fs::remove(tmpPath, ec);
    throw PlotError("gnuplot failed (exit " + std::to_string(code) + ") on " + (fs::path(dir) / script).string());
  }
  if (!fs::exists(tmpPath) || fs::file_size(tmpPath) == 0) {
    fs::remove(tmpPath, ec);
    throw PlotError("gnuplot wrote no image for " + (fs::path(dir) / script).string());
  }
  fs::rename(tmpPath, fs::path(dir) / png);
}

}  // namespace obsctl::demo
