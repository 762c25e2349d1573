#include "reference/c_compiler.hpp"

#include "util/text.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace obsctl::reference {
namespace {


// The line of the log that says what went wrong: the first with "error", else the first.
std::string firstErrorLine(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, first;
  while (std::getline(in, line)) {
    if (first.empty() && !line.empty()) first = line;
    if (line.find("error") != std::string::npos) return line;
  }
  return first.empty() ? "no output" : first;
}

// posix_spawn's file actions, released whatever happens.
struct FileActions {
  posix_spawn_file_actions_t a;
  FileActions() { posix_spawn_file_actions_init(&a); }
  ~FileActions() { posix_spawn_file_actions_destroy(&a); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
};

}  // namespace

std::vector<std::string> compilerCommand(const std::string& command) {
  std::vector<std::string> words = splitWords(command);
  if (words.empty()) {
    const char* env = std::getenv("OBSCTL_CC");
    if (env) words = splitWords(env);
  }
  if (words.empty()) words = {"cc"};
  return words;
}

void runCompiler(const std::vector<std::string>& compiler, const std::vector<std::string>& args,
                 const std::filesystem::path& workdir) {
  std::vector<std::string> all = compiler;
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : all) argv.push_back(s.data());
  argv.push_back(nullptr);

  const std::filesystem::path log = workdir / "compile.log";
  FileActions fa;
  posix_spawn_file_actions_addopen(&fa.a, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&fa.a, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&fa.a, STDIN_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &fa.a, nullptr, argv.data(), environ);
  if (rc != 0) throw CompileError("cannot run the C compiler '" + compiler[0] + "' (set OBSCTL_CC): " + std::strerror(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw CompileError("waiting for the C compiler '" + compiler[0] + "': " + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)  // posix_spawnp may report a missing program this way
    throw CompileError("cannot run the C compiler '" + compiler[0] + "' (set OBSCTL_CC)");
  throw CompileError("the C compiler '" + compiler[0] + "' failed on the reference loop: " + firstErrorLine(log));
}

}  // namespace obsctl::reference
