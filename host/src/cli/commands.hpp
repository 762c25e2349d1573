// The subcommands of obsctl. Each returns its exit code (exit_codes.hpp) and throws
// InputError for bad input; main() maps exceptions to codes.
#pragma once

#include <string>
#include <vector>

namespace obsctl::cli {

struct CommonOptions {
  bool verbose = false;
};

int runSynth(const std::string& specPath, const std::string& outDir, const CommonOptions& common);
int runVerify(const std::string& specPath, const std::string& gainsPath, const CommonOptions& common);
// The main job: synthesis, verification and the audit of published gains, with a summary.
int runDemo(const std::string& specPath, const std::string& auditGainsPath, const std::string& outDir,
            const CommonOptions& common);

struct SweepOptions {
  std::string parameter;
  std::vector<double> values;
  std::string csvPath;       // empty: no CSV
  std::string markdownPath;  // empty: no markdown
};
// Every method at every value of one spec parameter; exit 0 whenever the sweep ran.
int runSweep(const std::string& specPath, const SweepOptions& sweep, const CommonOptions& common);

}  // namespace obsctl::cli
