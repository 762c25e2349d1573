// The subcommands of obsctl. Each returns its exit code (exit_codes.hpp) and throws
// InputError for bad input; main() maps exceptions to codes.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "report/report.hpp"
#include "scope/scope_session.hpp"
#include "sampled/verdict.hpp"
#include "synth_run/synth_run.hpp"

namespace obsctl::cli {

struct CommonOptions {
  bool verbose = false;
};

struct VerifySummary {
  bool controller = false;
  bool observer = false;
  bool closedLoop = false;
  std::string worstObserverVertex;  // the most unstable vertex, when there is one
  double worstObserverAbscissa = 0.0;
  sampled::SampledVerdict sampled;  // the gains' sampled-data verdict at the spec's rate
};

// synth_run::synthesize on the spec, its refusal on stderr. sets: --set KEY=VALUE edits of
// the spec (spec/spec_edits.hpp); with any, the edited spec is written beside the outputs as
// spec.toml, and its bytes are what the hash covers. result: what the run found, for the main job.
int runSynth(const std::string& specPath, const std::string& outDir, const CommonOptions& common,
             synth_run::SynthResult* result = nullptr, const std::vector<std::string>& sets = {});
int runVerify(const std::string& specPath, const std::string& gainsPath, const CommonOptions& common,
              VerifySummary* summary = nullptr);
// The firmware build's rate policy: exit 0 when gains.json's sampled-data certificate holds
// at its rate, 3 (naming the certified range) when not.
int runRateCheck(const std::string& gainsPath, const CommonOptions& common);
// The firmware build's step-cost rule on step_cycles' simavr output: exit 0 and the budget
// on stdout, or 3 and the refusal with the measured figures on stderr.
int runStepBudget(const std::string& runPath, const CommonOptions& common);
struct MemoryBudgetOptions {
  std::string elf;
  std::string board;            // named in the line; with bootSection, its board::boardProfile
  std::uint64_t flashBytes = 0; // the application's limits (the board header's)
  std::uint64_t ramBytes = 0;
  bool bootSection = false;     // a bootloader: flash against the board's boot section, RAM not judged
};
// The firmware build's flash and static-RAM rule on an ELF: exit 0 and the use against the
// limits on stdout, or 3 and the first limit it is over on stderr.
int runMemoryBudget(const MemoryBudgetOptions& options, const CommonOptions& common);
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
  std::optional<long> index, count;  // a shard of the values (docs/campaigns.md)
  int jobs = 1;                // -j: values solved in parallel
  bool relaxationRows = false; // --relaxation-rows: DMVT with vertices and with the D-scaled relaxation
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
  bool hil = false;                  // HIL timing: plant double, chip float (docs/hil.md)
  std::string hilReplayPath;         // with hil: the timing CSV of a run, whose held ys to hold
  std::string compiler;              // empty: $OBSCTL_CC, else cc
};
// The host reference (common/loop compiled for this spec and gains) as a trajectory CSV.
int runSimulate(const std::string& specPath, const SimulateOptions& options, const CommonOptions& common);

struct SimavrOptions {
  std::string elf;
  double seconds = 10.0;
  std::string csvPath, pinsCsvPath, vcdPath;  // empty: not written
  std::string firmwarePath;                   // empty: gen/firmware.json beside the ELF
  std::vector<std::string> send;              // empty: START
  std::string scenario;                       // empty: the firmware's own
  double rateHz = 0.0;                        // 0: firmware.json's rate_hz
  double resistanceOhm = 3.9e3, capacitanceF = 33e-6;
  double pinsInterval = 1e-3;                 // seconds between pins CSV rows
  std::vector<std::string> tolerate;          // crash, corrupt, overrun
  bool secondsGiven = false;                  // --seconds was on the command line
  bool pty = false;                           // bridge UART0 to a pseudo-terminal, in real time
  double ptySlice = 100e-6;                   // simulated seconds between two looks at the pty
};
// The firmware ELF under simavr: trajectory CSV, pins CSV through the RC filter, VCD, summary.
int runSimavr(const SimavrOptions& options, const CommonOptions& common);

struct BoardOptions {
  bool pty = false;                  // the only mode: UART0 on a pseudo-terminal
  std::string board = "duemilanove"; // board::boardProfile
  std::string bootloader;            // empty: the board's, from Debian's arduino-core-avr
  std::string flashFile;             // empty: an erased flash every run
  double seconds = 0.0;
  bool secondsGiven = false;
  double ptySlice = 100e-6;
};
// A virtual Arduino on a pseudo-terminal: its bootloader, auto-reset on open, the UART's rate.
int runBoard(const BoardOptions& options, const CommonOptions& common);

struct LogOptions {
  std::string port;
  std::uint32_t baud = 1000000;
  std::string csvPath;               // empty: not written
  double seconds = 0.0;              // of streaming; 0: until SIGINT/SIGTERM
  std::vector<std::string> send;     // empty: START
  double rateHz = 1000.0;            // the firmware's loop rate, for t, when --rate is given
  bool rateGiven = false;            // else firmware.json's rate_hz
  std::string firmwarePath;          // the board's build's firmware.json: its samples' formats, rate and the scope's PWM map
  double timeout = 2.0;              // seconds to wait for each reply
  std::vector<std::string> tolerate; // corrupt, overrun, gap
  scope::ScopeOptions scope;                // the live scope while logging (docs/scope.md)
};
// A board's frames over a serial port (or obsctl simavr --pty) into the trajectory CSV.
int runLog(const LogOptions& options, const CommonOptions& common);

struct PlotOptions {
  std::string csvPath;
  std::string outPath;
  std::string firmwarePath;  // the firmware build's firmware.json: the PWM map
  double rateHz = 0.0;     // 0: from the rows' step and t
};
// One self-contained HTML page of a trajectory CSV with the live scope's views.
int runPlot(const PlotOptions& options, const CommonOptions& common);

struct CompareOptions {
  std::string pathA, pathB;
  double tolerance = 0.01;  // relative to each signal's peak in A
};
// Per signal: max absolute error, relative to the peak, first step over; exit 1 when over.
int runCompare(const CompareOptions& options, const CommonOptions& common);

struct HilOptions {
  std::string gainsPath;     // the gains the HIL firmware was built with
  std::string port;          // serial port of firmware/hil (e.g. the pty of `obsctl simavr --pty`)
  std::uint32_t baud = 1000000;
  std::string simavrElf;     // or: the HIL ELF run in simavr in this process, unpaced
  std::string scenario;      // empty: the spec's firmware.scenario
  double seconds = 5.0;
  std::string csvPath;       // trajectory CSV (the shared layout)
  std::string timingCsvPath; // per-step timing CSV (hil/timing_csv.hpp)
  double cpuHz = 16e6;       // the chip's clock, for its cycle counts (simavr: from the ELF)
  bool allowMissed = false;  // exit 0 despite missed deadlines (they are still reported)
  std::string compiler;
  scope::ScopeOptions scope;        // the live scope while the loop runs (docs/scope.md)
};
// The plant on the host in double against firmware/hil, closed over the link, in HIL timing.
int runHil(const std::string& specPath, const HilOptions& options, const CommonOptions& common);
struct CampaignOptions {
  std::string outDir;              // results folder: DIR/runs/, and the summary
  std::optional<long> index, count;  // the shard (index also from the environment)
  bool merge = false;
  std::optional<long> run;         // replay this run alone
  std::string csvPath;             // with run: its trajectory, every step
  std::string compiler;            // empty: $OBSCTL_CC, else cc
  std::string gainsPath;           // empty: the campaign file's gains
  std::string buildsDir;           // the simavr backend's firmware builds; empty: DIR/firmware
};
// Monte Carlo runs of the design (docs/campaigns.md): a shard's runs, one run replayed, or
// the merge of every run's record into the summary.
int runCampaign(const std::string& campaignPath, const CampaignOptions& options, const CommonOptions& common);
// The paper's claims beside obsctl's measurements: DIR/paper-reproduction.md and figures.
int runReport(const report::ReportOptions& options, const CommonOptions& common);

}  // namespace obsctl::cli
