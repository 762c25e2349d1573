// The host C compiler, run as a child process to build the reference library. Which
// compiler: the command given, else $OBSCTL_CC, else "cc"; it may carry arguments
// ("ccache cc", "gcc-12 -m64"), split at spaces.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace obsctl::reference {

// The compiler could not be run or refused the code: what() is one line (the command's
// first word and the first error line of its output).
class CompileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The command to use: `command` unless empty, else $OBSCTL_CC unless empty, else "cc".
std::vector<std::string> compilerCommand(const std::string& command = {});

// Runs compiler + args in `workdir`, output to workdir/compile.log. Throws CompileError
// when it cannot start, is killed or exits non-zero.
void runCompiler(const std::vector<std::string>& compiler, const std::vector<std::string>& args,
                 const std::filesystem::path& workdir);

}  // namespace obsctl::reference
