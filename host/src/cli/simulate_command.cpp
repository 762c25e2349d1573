// obsctl simulate: the host reference of a spec and gains, as a trajectory CSV with the
// firmware's columns and sampling, so it lines up frame by frame with `obsctl simavr`.
#include <cmath>
#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/run_length.hpp"
#include "hil/simulate_hil.hpp"
#include "hil/timing_csv.hpp"
#include "io/gains_file.hpp"
#include "reference/c_compiler.hpp"
#include "reference/continuous_reference.hpp"
#include "codegen/host_reference.hpp"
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

  trajectory::Trajectory t;
  std::string what;
  if (options.hil) {
    try {
      std::vector<std::uint32_t> ySteps;
      if (!options.hilReplayPath.empty()) ySteps = hil::readYSteps(options.hilReplayPath);
      const hil::HilRun run = hil::simulateHil(spec, gains.K, gains.L, scenario, steps, options.compiler, ySteps);
      for (const trajectory::Sample& s : run.trajectory.samples)
        if (s.step % decimation == 0) t.samples.push_back(s);
      t.n = run.trajectory.n;
      t.m = run.trajectory.m;
      t.p = run.trajectory.p;
      for (std::size_t i = 0; i < t.samples.size(); ++i) t.samples[i].seq = static_cast<std::uint32_t>(i);
    } catch (const reference::CompileError& e) {
      std::cerr << "obsctl: simulate: " << e.what() << "\n";
      return exit_code::internal;
    }
    what = "HIL timing (plant double, observer and controller float as on the chip, y as f32; docs/hil.md)";
  } else if (options.continuous) {
    reference::ContinuousOptions c;
    c.scenario = scenario;
    c.steps = steps;
    c.decimation = decimation;
    reference::Dopri5Stats stats;
    t = reference::runContinuous(spec, gains.K, gains.L, c, &stats);
    what = "continuous (DOPRI5, rtol = atol = 1e-10, " + std::to_string(stats.accepted) + " steps, " +
           std::to_string(stats.rejected) + " rejected)";
  } else {
    const auto precision = options.precision == "float"   ? reference::Precision::Float
                           : options.precision == "fixed" ? reference::Precision::Fixed
                                                          : reference::Precision::Double;
    try {
      const reference::DiscreteReference ref = codegen::hostReference(spec, gains.K, gains.L, precision, options.compiler);
      t = ref.run(scenario, steps, decimation);
    } catch (const reference::CompileError& e) {
      std::cerr << "obsctl: simulate: " << e.what() << "\n";
      return exit_code::internal;
    }
    what = "discrete " + options.precision + " (common/loop, " + spec.firmware.integrator + " at " +
           std::to_string(static_cast<long>(spec.firmware.rateHz)) + " Hz)";
  }
  trajectory::writeCsv(options.csvPath, t);
  std::cout << "simulate: " << spec.name << ", scenario " << noiseScenarios()[static_cast<std::size_t>(scenario)].name
            << ", " << steps << " steps, every " << decimation << ": " << t.samples.size() << " rows, " << what << " -> "
            << options.csvPath << "\n";
  return exit_code::ok;
}

}  // namespace obsctl::cli
