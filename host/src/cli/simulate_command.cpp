// obsctl simulate: the host reference of a spec and gains, as a trajectory CSV with the
// firmware's columns and sampling, so it lines up frame by frame with `obsctl simavr`.
#include <cmath>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/run_length.hpp"
#include "hil/timing_csv.hpp"
#include "host_trajectory/host_trajectory.hpp"
#include "io/gains_file.hpp"
#include "reference/c_compiler.hpp"
#include "spec/noise_scenarios.hpp"
#include "spec/input_error.hpp"
#include "spec/spec.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::cli {

int runSimulate(const std::string& specPath, const SimulateOptions& options, const CommonOptions& common) {
  (void)common;
  // Command-line checks first: they need no file.
  if (!(std::isfinite(options.seconds) && options.seconds > 0.0))
    throw InputError("command line", "--seconds", "must be a positive finite number of seconds");
  if (options.decimation < 0) throw InputError("command line", "--decimation", "must be at least 1");
  if (options.precision != "double" && options.precision != "float" && options.precision != "fixed")
    throw InputError("command line", "--precision", "must be double, float or fixed, not '" + options.precision + "'");
  if (options.continuous && options.precisionGiven)
    throw InputError("command line", "--precision", "does not apply to --continuous (it integrates in double)");
  if (!options.hilReplayPath.empty() && !options.hil)
    throw InputError("command line", "--replay", "needs --hil");
  if (options.hil && (options.continuous || options.precisionGiven))
    throw InputError("command line", "--hil", "fixes the arithmetic (plant double, chip float): no --continuous or --precision");

  const Spec spec = loadSpec(specPath);
  const io::Gains gains = io::readGains(options.gainsPath, spec.n(), spec.m(), spec.p());
  const int scenario = noiseScenarioIndex(options.scenario.empty() ? spec.firmware.scenario : options.scenario);
  const std::uint32_t steps = stepsFor(options.seconds, spec.firmware.rateHz);
  const auto decimation = static_cast<std::uint32_t>(options.decimation > 0 ? options.decimation : spec.firmware.decimation);

  host_trajectory::Request request;
  request.model = options.hil          ? host_trajectory::Model::HilTiming
                  : options.continuous ? host_trajectory::Model::Continuous
                                       : host_trajectory::Model::Discrete;
  request.precision = options.precision == "float"   ? reference::Precision::Float
                      : options.precision == "fixed" ? reference::Precision::Fixed
                                                     : reference::Precision::Double;
  request.scenario = scenario;
  request.steps = steps;
  request.decimation = decimation;
  if (!options.hilReplayPath.empty()) request.heldYSteps = hil::readYSteps(options.hilReplayPath);
  request.compiler = options.compiler;
  host_trajectory::HostTrajectory run;
  try {
    run = host_trajectory::simulate(spec, gains.K, gains.L, request);
  } catch (const reference::CompileError& e) {
    std::cerr << "obsctl: simulate: " << e.what() << "\n";
    return exit_code::internal;
  }
  const trajectory::Trajectory& t = run.trajectory;
  trajectory::writeCsv(options.csvPath, t);
  std::cout << "simulate: " << spec.name << ", scenario " << noiseScenarios()[static_cast<std::size_t>(scenario)].name
            << ", " << steps << " steps, every " << decimation << ": " << t.samples.size() << " rows, " << run.model << " -> "
            << options.csvPath << "\n";
  return exit_code::ok;
}

}  // namespace obsctl::cli
