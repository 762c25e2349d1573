// The subcommands of obsctl. Each returns its exit code (exit_codes.hpp) and throws
// InputError for bad input; main() maps exceptions to codes.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace obsctl::cli {

struct CommonOptions {
  bool verbose = false;
};

// What the main job's summary repeats of each stage.
struct SynthSummary {
  Eigen::MatrixXd K, L;
  double costBound = 0.0;
  double minRelativeMargin = 0.0;
  int vertices = 0;
};
struct VerifySummary {
  bool controller = false;
  bool observer = false;
  bool closedLoop = false;
  std::string worstObserverVertex;  // the most unstable vertex, when there is one
  double worstObserverAbscissa = 0.0;
};

int runSynth(const std::string& specPath, const std::string& outDir, const CommonOptions& common,
             SynthSummary* summary = nullptr);
int runVerify(const std::string& specPath, const std::string& gainsPath, const CommonOptions& common,
              VerifySummary* summary = nullptr);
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
