// The subcommands of obsctl. Each returns its exit code (exit_codes.hpp) and throws
// InputError for bad input; main() maps exceptions to codes.
#pragma once

#include <string>

namespace obsctl::cli {

struct CommonOptions {
  bool verbose = false;
};

int runSynth(const std::string& specPath, const std::string& outDir, const CommonOptions& common);
int runVerify(const std::string& specPath, const std::string& gainsPath, const CommonOptions& common);
// The main job: synthesis, verification and the audit of published gains, with a summary.
int runDemo(const std::string& specPath, const std::string& auditGainsPath, const std::string& outDir,
            const CommonOptions& common);

}  // namespace obsctl::cli
