#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/input_error.hpp"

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

  CLI::App* synth = app.add_subcommand("synth", "Synthesise K and L, verify them exactly, write gains.json and obsctl_gains.h");
  synth->add_option("spec", spec, "Plant spec (TOML)")->required();
  synth->add_option("-o,--out", out, "Output directory")->required();

  CLI::App* verify = app.add_subcommand("verify", "Audit gains against a spec, without trusting their source");
  verify->add_option("spec", spec, "Plant spec (TOML)")->required();
  verify->add_option("--gains", gains, "Gains file (JSON with K and L, optionally Pc and P0)")->required();

  CLI::App* demo = app.add_subcommand("demo", "The main job: synthesis, verification, audit of the paper's gains");
  demo->add_option("spec", spec, "Plant spec (TOML)")->required();
  demo->add_option("--audit", audit, "Published gains to audit")->required();
  demo->add_option("-o,--out", out, "Output directory")->required();

  cli::SweepOptions sweepOptions;
  CLI::App* sweep = app.add_subcommand("sweep", "Every method (DMVT, classical Lipschitz, S-procedure) over values of one spec parameter");
  sweep->add_option("spec", spec, "Plant spec (TOML)")->required();
  sweep->add_option("--param", sweepOptions.parameter, "Name of a [parameters] entry")->required();
  sweep->add_option("--values", sweepOptions.values, "Comma-separated values")->required()->delimiter(',');
  sweep->add_option("--csv", sweepOptions.csvPath, "Write one CSV row per value, method and step");
  sweep->add_option("--md", sweepOptions.markdownPath, "Write a markdown table");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_code::ok : exit_code::badInput;
  }
  try {
    if (*synth) return cli::runSynth(spec, out, common);
    if (*verify) return cli::runVerify(spec, gains, common);
    if (*demo) return cli::runDemo(spec, audit, out, common);
    if (*sweep) return cli::runSweep(spec, sweepOptions, common);
  } catch (const InputError& e) {
    std::cerr << "obsctl: " << e.what() << "\n";
    return exit_code::badInput;
  } catch (const std::exception& e) {
    std::cerr << "obsctl: internal error: " << e.what() << "\n";
    return exit_code::internal;
  }
  return exit_code::internal;
}
