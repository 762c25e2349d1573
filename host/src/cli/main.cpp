#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/input_error.hpp"
#include "spec/noise_scenarios.hpp"

namespace {

void addScopeOptions(CLI::App* command, obsctl::scope::ScopeOptions& o) {
  command->add_flag("--scope", o.enabled, "Serve the live scope meanwhile (prints 'scope: URL'; docs/scope.md)");
  command->add_option("--scope-listen", o.listen, "The scope's ADDRESS:PORT (default 127.0.0.1:8150; port 0: any free)");
  command->add_flag("--scope-allow-remote", o.allowRemote, "Let --scope-listen be a non-loopback address (needs --scope-token)");
  command->add_option("--scope-token", o.token, "Token every scope request must carry (?token=), at least 16 characters");
  command->add_option("--scope-history", o.history, "Rows kept for a page that opens or reloads (default 65536)");
}

}  // namespace

int main(int argc, char** argv) {
  using namespace obsctl;
  CLI::App app{"obsctl: observer-based guaranteed-cost control for Lipschitz systems, from spec to firmware"};
  app.require_subcommand(1);
  cli::CommonOptions common;
  app.add_flag("-v,--verbose", common.verbose, "Show the solver's own output and every vertex");

  std::string spec;
  std::string out = "out";
  std::string gains;
  std::string audit;

  CLI::App* synth = app.add_subcommand("synth", "Synthesise K and L, verify them exactly, write gains.json, obsctl_gains.h and firmware.json");
  synth->add_option("spec", spec, "Plant spec (TOML)")->required();
  synth->add_option("-o,--out", out, "Output directory")->required();
  std::vector<std::string> sets;
  synth->add_option("--set", sets, "KEY=VALUE: a spec key set to a TOML value (firmware.rate_hz=5000; repeatable); "
                                   "the edited spec is written as spec.toml beside the outputs")
      ->take_all();

  CLI::App* verify = app.add_subcommand("verify", "Audit gains against a spec, without trusting their source");
  verify->add_option("spec", spec, "Plant spec (TOML)")->required();
  verify->add_option("--gains", gains, "Gains file (JSON with K and L, optionally Pc and P0)")->required();

  CLI::App* rateCheck = app.add_subcommand("rate-check", "The firmware build's rate rule: refuse a rate_hz the gains' sampled-data certificate does not cover");
  rateCheck->add_option("gains", gains, "gains.json written by obsctl synth")->required();
  std::string stepRun;
  CLI::App* stepBudget = app.add_subcommand(
      "step-budget", "The firmware build's step-cost rule: refuse a rate_hz the measured step cannot sustain");
  stepBudget->add_option("run", stepRun, "What step_cycles.elf printed under simavr")->required();
  cli::MemoryBudgetOptions memoryOptions;
  CLI::App* memoryBudget = app.add_subcommand(
      "memory-budget", "The firmware build's memory rule: an ELF's flash and static RAM against the board's limits");
  memoryBudget->add_option("elf", memoryOptions.elf, "AVR ELF")->required();
  memoryBudget->add_option("--board", memoryOptions.board, "The board it is for")->required();
  CLI::Option* flashOption = memoryBudget->add_option("--flash-bytes", memoryOptions.flashBytes,
                                                      "Flash the application may take (the board header's OBSCTL_BOARD_FLASH_BYTES)");
  CLI::Option* ramOption = memoryBudget->add_option("--ram-bytes", memoryOptions.ramBytes,
                                                    "Static RAM it may take (OBSCTL_BOARD_STATIC_RAM_BYTES)");
  memoryBudget->add_flag("--boot-section", memoryOptions.bootSection,
                         "A bootloader: flash against the board's boot section (obsctl board's), RAM not judged")
      ->excludes(flashOption)
      ->excludes(ramOption);

  cli::DemoOptions demoOptions;
  CLI::App* demo = app.add_subcommand("demo", "The main job: synthesis, verification, audit of the paper's gains, "
                                              "and with --elf the firmware under simavr against the host reference, with plots");
  demo->add_option("spec", spec, "Plant spec (TOML)")->required();
  demo->add_option("--audit", audit, "Published gains to audit")->required();
  demo->add_option("-o,--out", out, "Output directory")->required();
  demo->add_option("--elf", demoOptions.elf, "Firmware ELF (its gen/gains.json and gen/obsctl_gains.h beside it)");
  demo->add_option("--seconds", demoOptions.seconds, "Simulated seconds per scenario (simavr and reference)")
      ->default_val(10.0);

  cli::SweepOptions sweepOptions;
  CLI::App* sweep = app.add_subcommand("sweep", "Every method (DMVT, classical Lipschitz, S-procedure) over values of one spec parameter");
  sweep->add_option("spec", spec, "Plant spec (TOML)")->required();
  sweep->add_option("--param", sweepOptions.parameter, "Name of a [parameters] entry")->required();
  sweep->add_option("--values", sweepOptions.values, "Comma-separated values")->required()->delimiter(',');
  sweep->add_option("--csv", sweepOptions.csvPath, "Write one CSV row per value, method and step");
  sweep->add_option("--md", sweepOptions.markdownPath, "Write a markdown table");
  long sweepIndex = -1, sweepCount = 0;
  CLI::Option* sweepIndexOption =
      sweep->add_option("--index", sweepIndex, "This shard of the values, 0..count-1 (default: $SLURM_ARRAY_TASK_ID, $JOB_COMPLETION_INDEX, 0)");
  CLI::Option* sweepCountOption = sweep->add_option("--count", sweepCount, "Shards the values are split into (default 1)");
  sweep->add_option("-j,--jobs", sweepOptions.jobs, "Values solved in parallel (output order stays the values' order)")
      ->check(CLI::Range(1, 64));
  sweep->add_flag("--relaxation-rows", sweepOptions.relaxationRows,
                  "DMVT rows twice: every vertex, and the D-scaled relaxation (relaxation = \"d-scaling\")");

  cli::SimulateOptions simulateOptions;
  CLI::App* simulate = app.add_subcommand("simulate", "Host reference: the firmware's loop compiled for SPEC and gains, or the continuous loop");
  simulate->add_option("spec", spec, "Plant spec (TOML)")->required();
  simulate->add_option("--gains", simulateOptions.gainsPath, "Gains file (JSON with K and L)")->required();
  simulate->add_option("--scenario", simulateOptions.scenario, noiseScenarioNameList(" | ") + " (default: the spec's)");
  simulate->add_option("--seconds", simulateOptions.seconds, "Simulated seconds (default 10)");
  simulate->add_option("--csv", simulateOptions.csvPath, "Trajectory CSV to write")->required();
  CLI::Option* precisionOption =
      simulate->add_option("--precision", simulateOptions.precision, "double (default), float (the chip's float step) or fixed (the chip's fixed-point step)");
  simulate->add_option("--decimation", simulateOptions.decimation, "Write every Nth step (default: the spec's)");
  simulate->add_flag("--continuous", simulateOptions.continuous, "Integrate the continuous-time loop (DOPRI5, tol 1e-10)");
  simulate->add_option("--cc", simulateOptions.compiler, "C compiler for the loop (default: $OBSCTL_CC, else cc)");
  simulate->add_flag("--hil", simulateOptions.hil, "HIL timing: plant in double, observer and controller in float (docs/hil.md)");
  simulate->add_option("--replay", simulateOptions.hilReplayPath, "With --hil: hold the ys an obsctl hil run held (its --timing-csv)");

  cli::HilOptions hilOptions;
  CLI::App* hil = app.add_subcommand("hil", "Hardware in the loop: the plant on the host against firmware/hil (HIL=1) over a port");
  hil->add_option("spec", spec, "Plant spec (TOML) the HIL firmware was built from")->required();
  hil->add_option("--gains", hilOptions.gainsPath, "Gains file the firmware was built with")->required();
  CLI::Option* hilPort = hil->add_option("--port", hilOptions.port, "Serial port (a board, or the pty of obsctl simavr --pty)");
  hil->add_option("--baud", hilOptions.baud, "Line rate of --port (default 1000000)");
  hil->add_option("--simavr", hilOptions.simavrElf, "Instead of a port: run this HIL ELF in simavr here, unpaced")->excludes(hilPort);
  hil->add_option("--scenario", hilOptions.scenario, noiseScenarioNameList(" | ") + " (default: the spec's)");
  hil->add_option("--seconds", hilOptions.seconds, "Loop seconds (default 5)");
  hil->add_option("--csv", hilOptions.csvPath, "Trajectory CSV (the columns of obsctl simavr)");
  hil->add_option("--timing-csv", hilOptions.timingCsvPath, "Per-step timing CSV: round trip, turnaround, missed deadlines");
  hil->add_option("--cpu-hz", hilOptions.cpuHz, "The chip's clock for its cycle counts (default 16e6; simavr: the ELF's)");
  hil->add_flag("--allow-missed", hilOptions.allowMissed, "Exit 0 despite missed deadlines (still counted and reported)");
  hil->add_option("--cc", hilOptions.compiler, "C compiler for the plant (default: $OBSCTL_CC, else cc)");
  addScopeOptions(hil, hilOptions.scope);

  cli::SimavrOptions simavrOptions;
  CLI::App* simavr = app.add_subcommand("simavr", "Run a firmware ELF under simavr, unpaced: trajectory CSV, PWM pins through the RC filter, VCD");
  simavr->add_option("elf", simavrOptions.elf, "Firmware ELF (mcu and clock from its .mmcu section)")->required();
  CLI::Option* simavrSeconds =
      simavr->add_option("--seconds", simavrOptions.seconds, "Simulated seconds from power-up (default 10; with --pty: until Ctrl-C)");
  simavr->add_flag("--pty", simavrOptions.pty, "Bridge UART0 to a pseudo-terminal in real time; prints 'pty: PATH'");
  simavr->add_option("--pty-slice", simavrOptions.ptySlice, "With --pty: simulated seconds per bridge slice (default 1e-4)");
  simavr->add_option("--csv", simavrOptions.csvPath, "Trajectory CSV of the SAMPLE frames");
  simavr->add_option("--pins-csv", simavrOptions.pinsCsvPath, "PWM duty and RC filter output per pin");
  simavr->add_option("--vcd", simavrOptions.vcdPath, "PWM pin edges as VCD (GTKWave)");
  simavr->add_option("--send", simavrOptions.send, "Command instead of START (repeatable, in order): start, stop, reset, ping, status, scenario=S, decimation=D");
  simavr->add_option("--scenario", simavrOptions.scenario, noiseScenarioNameList(" | ") + ", sent before START");
  simavr->add_option("--firmware", simavrOptions.firmwarePath, "The ELF's firmware.json (default: gen/firmware.json beside the ELF)");
  simavr->add_option("--rate", simavrOptions.rateHz, "Loop rate in Hz (default: firmware.json's)");
  simavr->add_option("--rc-r", simavrOptions.resistanceOhm, "RC filter resistance in ohm (default 3900)");
  simavr->add_option("--rc-c", simavrOptions.capacitanceF, "RC filter capacitance in farad (default 33e-6)");
  simavr->add_option("--pins-interval", simavrOptions.pinsInterval, "Seconds between pins CSV rows (default 0.001)");
  simavr->add_option("--tolerate", simavrOptions.tolerate, "Exit 0 despite: crash, corrupt, overrun (repeatable)");

  cli::BoardOptions boardOptions;
  CLI::App* boardCmd = app.add_subcommand("board", "A virtual Arduino on a pseudo-terminal: the real bootloader, auto-reset on open (avrdude flashes it)");
  boardCmd->add_flag("--pty", boardOptions.pty, "UART0 on a pseudo-terminal in real time; prints 'pty: PATH' (required)");
  boardCmd->add_option("--board", boardOptions.board, "duemilanove (default) or uno");
  boardCmd->add_option("--bootloader", boardOptions.bootloader, "Bootloader HEX (default: the board's from arduino-core-avr)");
  boardCmd->add_option("--flash-file", boardOptions.flashFile, "Keep the flash in this file between runs (read at start, written at exit)");
  CLI::Option* boardSeconds = boardCmd->add_option("--seconds", boardOptions.seconds, "Seconds to run (default: until Ctrl-C)");
  boardCmd->add_option("--pty-slice", boardOptions.ptySlice, "Simulated seconds per bridge slice (default 1e-4)");

  cli::LogOptions logOptions;
  CLI::App* logCmd = app.add_subcommand("log", "Log a board's frames over a serial port (or obsctl simavr --pty) to the trajectory CSV");
  logCmd->add_option("--port", logOptions.port, "Serial port: /dev/ttyUSB0, /dev/ttyACM0, a pty")->required();
  logCmd->add_option("--baud", logOptions.baud, "Line rate (default 1000000)");
  logCmd->add_option("--csv", logOptions.csvPath, "Trajectory CSV of the SAMPLE frames (written at the end, also on Ctrl-C)");
  logCmd->add_option("--seconds", logOptions.seconds, "Seconds to log after the commands (default: until Ctrl-C)");
  logCmd->add_option("--send", logOptions.send, "Command instead of START (repeatable, in order): start, stop, reset, ping, status, scenario=S, decimation=D");
  logCmd->add_option("--rate", logOptions.rateHz, "The firmware's loop rate in Hz, for t (default: --firmware's)");
  logCmd->add_option("--firmware", logOptions.firmwarePath, "The firmware.json of the board's firmware build (gen/ beside the ELF): the formats its samples are converted with (its spec hash must be the board's), the rate and the scope's PWM map; required");
  logCmd->add_option("--timeout", logOptions.timeout, "Seconds to wait for each reply (default 2)");
  logCmd->add_option("--tolerate", logOptions.tolerate, "Exit 0 despite: corrupt, overrun, gap (repeatable)");
  addScopeOptions(logCmd, logOptions.scope);

  cli::PlotOptions plotOptions;
  CLI::App* plotCmd = app.add_subcommand("plot", "One self-contained HTML page of a trajectory CSV, with the live scope's views");
  plotCmd->add_option("csv", plotOptions.csvPath, "Trajectory CSV (obsctl log, simavr, simulate, hil)")->required();
  plotCmd->add_option("-o,--out", plotOptions.outPath, "HTML file to write")->required();
  plotCmd->add_option("--firmware", plotOptions.firmwarePath, "The firmware build's firmware.json: model its PWM pins' RC outputs");
  plotCmd->add_option("--rate", plotOptions.rateHz, "The loop rate in Hz (default: from the rows' step and t)");

  cli::CompareOptions compareOptions;
  CLI::App* compare = app.add_subcommand("compare", "Compare two trajectory CSVs signal by signal; exit 1 when over tolerance");
  compare->add_option("a", compareOptions.pathA, "Reference trajectory CSV")->required();
  compare->add_option("b", compareOptions.pathB, "Trajectory CSV to check")->required();
  compare->add_option("--tol", compareOptions.tolerance, "Tolerance relative to each signal's peak in A (default 0.01)");

  report::ReportOptions reportOptions;
  CLI::App* reportCmd = app.add_subcommand("report", "The paper's claims beside what obsctl measures: DIR/paper-reproduction.md and its figures");
  reportCmd->add_option("-o,--out", reportOptions.outDir, "Output directory")->default_val(reportOptions.outDir);
  reportCmd->add_option("--claims", reportOptions.claimsPath, "The paper's statements, quoted")->default_val(reportOptions.claimsPath);
  reportCmd->add_option("--spec", reportOptions.designSpec, "The robot spec (audit, design, scenarios)")->default_val(reportOptions.designSpec);
  reportCmd->add_option("--table-spec", reportOptions.tableSpec, "Table I's spec (linear output)")->default_val(reportOptions.tableSpec);
  reportCmd->add_option("--elf", reportOptions.elf, "Firmware ELF (gen/ beside it)")->default_val(reportOptions.elf);
  reportCmd->add_option("--seconds", reportOptions.seconds, "Simulated seconds per scenario")->default_val(reportOptions.seconds);
  reportCmd->add_option("--values", reportOptions.values, "Table I's gamma values (default: the example's and the paper's)")->delimiter(',');

  std::string campaignPath;
  cli::CampaignOptions campaignOptions;
  long campaignIndex = -1, campaignCount = 0, campaignRun = -1;
  CLI::App* campaignCmd = app.add_subcommand("campaign", "Monte Carlo runs of the design: starts, plant mismatch, noise (docs/campaigns.md)");
  campaignCmd->add_option("campaign", campaignPath, "Campaign file (TOML)")->required();
  campaignCmd->add_option("-o,--out", campaignOptions.outDir, "Results folder (runs/ of records, the summary)");
  CLI::Option* campaignIndexOption =
      campaignCmd->add_option("--index", campaignIndex, "This shard, 0..count-1 (default: $SLURM_ARRAY_TASK_ID, $JOB_COMPLETION_INDEX, 0)");
  CLI::Option* campaignCountOption = campaignCmd->add_option("--count", campaignCount, "Shards the runs are split into (default 1)");
  campaignCmd->add_flag("--merge", campaignOptions.merge, "Merge every run's record: DIR/summary.md, results.csv, plots");
  CLI::Option* campaignRunOption = campaignCmd->add_option("--run", campaignRun, "Replay this run alone; prints its record");
  campaignCmd->add_option("--csv", campaignOptions.csvPath, "With --run: the run's trajectory CSV, every step");
  campaignCmd->add_option("--gains", campaignOptions.gainsPath, "Gains file instead of the campaign file's gains");
  campaignCmd->add_option("--builds", campaignOptions.buildsDir,
                          "backend simavr: folder of the firmware builds, one per plant (default: DIR/firmware; campaigns may share one)");
  campaignCmd->add_option("--cc", campaignOptions.compiler, "C compiler for the loop (default: $OBSCTL_CC, else cc)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_code::ok : exit_code::badInput;
  }
  try {
    if (*synth) return cli::runSynth(spec, out, common, nullptr, sets);
    if (*verify) return cli::runVerify(spec, gains, common);
    if (*rateCheck) return cli::runRateCheck(gains, common);
    if (*stepBudget) return cli::runStepBudget(stepRun, common);
    if (*memoryBudget) {
      if (!memoryOptions.bootSection && (flashOption->count() == 0 || ramOption->count() == 0))
        throw InputError("memory-budget", "--flash-bytes, --ram-bytes", "both needed unless --boot-section");
      return cli::runMemoryBudget(memoryOptions, common);
    }
    if (*demo) return cli::runDemo(spec, audit, out, demoOptions, common);
    if (*sweep) {
      if (sweepIndexOption->count() > 0) sweepOptions.index = sweepIndex;
      if (sweepCountOption->count() > 0) sweepOptions.count = sweepCount;
      return cli::runSweep(spec, sweepOptions, common);
    }
    if (*simavr) {
      simavrOptions.secondsGiven = simavrSeconds->count() > 0;
      return cli::runSimavr(simavrOptions, common);
    }
    if (*logCmd) {
      logOptions.rateGiven = logCmd->count("--rate") > 0;
      return cli::runLog(logOptions, common);
    }
    if (*boardCmd) {
      boardOptions.secondsGiven = boardSeconds->count() > 0;
      return cli::runBoard(boardOptions, common);
    }
    if (*compare) return cli::runCompare(compareOptions, common);
    if (*plotCmd) return cli::runPlot(plotOptions, common);
    if (*hil) return cli::runHil(spec, hilOptions, common);
    if (*reportCmd) return cli::runReport(reportOptions, common);
    if (*campaignCmd) {
      if (campaignIndexOption->count() > 0) campaignOptions.index = campaignIndex;
      if (campaignCountOption->count() > 0) campaignOptions.count = campaignCount;
      if (campaignRunOption->count() > 0) campaignOptions.run = campaignRun;
      return cli::runCampaign(campaignPath, campaignOptions, common);
    }
    if (*simulate) {
      simulateOptions.precisionGiven = precisionOption->count() > 0;
      return cli::runSimulate(spec, simulateOptions, common);
    }
  } catch (const InputError& e) {
    std::cerr << "obsctl: " << e.what() << "\n";
    return exit_code::badInput;
  } catch (const std::exception& e) {
    std::cerr << "obsctl: internal error: " << e.what() << "\n";
    return exit_code::internal;
  }
  return exit_code::internal;
}
