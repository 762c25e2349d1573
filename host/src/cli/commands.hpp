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
struct DemoOptions {
  std::string elf;       // empty: no firmware stage
  double seconds = 10.0; // simulated, per scenario
};
// The main job: synthesis, verification and the audit of published gains; with an ELF, per
// scenario the firmware under simavr against the host reference, plots; then a summary.
int runDemo(const std::string& specPath, const std::string& auditGainsPath, const std::string& outDir,
            const DemoOptions& options, const CommonOptions& common);

struct SweepOptions {
  std::string parameter;
  std::vector<double> values;
  std::string csvPath;       // empty: no CSV
  std::string markdownPath;  // empty: no markdown
};
// Every method at every value of one spec parameter; exit 0 whenever the sweep ran.
int runSweep(const std::string& specPath, const SweepOptions& sweep, const CommonOptions& common);

struct SimulateOptions {
  std::string gainsPath;
  std::string scenario;  // empty: the spec's firmware.scenario
  double seconds = 10.0;
  std::string csvPath;
  std::string precision = "double";  // double | float | fixed
  bool precisionGiven = false;       // --precision was on the command line
  int decimation = 0;                // 0: the spec's firmware.decimation
  bool continuous = false;           // DOPRI5 on the continuous-time loop instead
  std::string compiler;              // empty: $OBSCTL_CC, else cc
};
// The host reference (common/loop compiled for this spec and gains) as a trajectory CSV.
int runSimulate(const std::string& specPath, const SimulateOptions& options, const CommonOptions& common);

struct SimavrOptions {
  std::string elf;
  double seconds = 10.0;
  std::string csvPath, pinsCsvPath, vcdPath;  // empty: not written
  std::string headerPath;                     // empty: gen/obsctl_gains.h beside the ELF
  std::vector<std::string> send;              // empty: START
  std::string scenario;                       // empty: the firmware's own
  double rateHz = 0.0;                        // 0: the header's OBSCTL_RATE_HZ
  double resistanceOhm = 3.9e3, capacitanceF = 33e-6;
  double pinsInterval = 1e-3;                 // seconds between pins CSV rows
  std::vector<std::string> tolerate;          // crash, corrupt, overrun
};
// The firmware ELF under simavr: trajectory CSV, pins CSV through the RC filter, VCD, summary.
int runSimavr(const SimavrOptions& options, const CommonOptions& common);

struct CompareOptions {
  std::string pathA, pathB;
  double tolerance = 0.01;  // relative to each signal's peak in A
};
// Per signal: max absolute error, relative to the peak, first step over; exit 1 when over.
int runCompare(const CompareOptions& options, const CommonOptions& common);

}  // namespace obsctl::cli
