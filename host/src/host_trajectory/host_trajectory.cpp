#include "host_trajectory/host_trajectory.hpp"

#include "codegen/host_reference.hpp"
#include "hil/simulate_hil.hpp"
#include "reference/continuous_reference.hpp"

namespace obsctl::host_trajectory {

namespace {

const char* precisionName(reference::Precision p) {
  switch (p) {
    case reference::Precision::Float:
      return "float";
    case reference::Precision::Fixed:
      return "fixed";
    case reference::Precision::Double:
      break;
  }
  return "double";
}

// Every step of the HIL run, decimated like the firmware's SAMPLE stream and renumbered.
trajectory::Trajectory hilTiming(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, const Request& r) {
  const hil::HilRun run = hil::simulateHil(spec, K, L, r.scenario, r.steps, r.compiler, r.heldYSteps);
  trajectory::Trajectory t;
  for (const trajectory::Sample& s : run.trajectory.samples)
    if (s.step % r.decimation == 0) t.samples.push_back(s);
  t.n = run.trajectory.n;
  t.m = run.trajectory.m;
  t.p = run.trajectory.p;
  for (std::size_t i = 0; i < t.samples.size(); ++i) t.samples[i].seq = static_cast<std::uint32_t>(i);
  return t;
}

}  // namespace

HostTrajectory simulate(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, const Request& request) {
  HostTrajectory h;
  switch (request.model) {
    case Model::HilTiming:
      h.trajectory = hilTiming(spec, K, L, request);
      h.model = "HIL timing (plant double, observer and controller float as on the chip, y as f32; docs/hil.md)";
      return h;
    case Model::Continuous: {
      reference::ContinuousOptions c;
      c.scenario = request.scenario;
      c.steps = request.steps;
      c.decimation = request.decimation;
      reference::Dopri5Stats stats;
      h.trajectory = reference::runContinuous(spec, K, L, c, &stats);
      h.model = "continuous (DOPRI5, rtol = atol = 1e-10, " + std::to_string(stats.accepted) + " steps, " +
                std::to_string(stats.rejected) + " rejected)";
      return h;
    }
    case Model::Discrete:
      break;
  }
  const reference::DiscreteReference ref = codegen::hostReference(spec, K, L, request.precision, request.compiler);
  h.trajectory = ref.run(request.scenario, request.steps, request.decimation);
  h.model = std::string("discrete ") + precisionName(request.precision) + " (common/loop, " + spec.firmware.integrator + " at " +
            std::to_string(static_cast<long>(spec.firmware.rateHz)) + " Hz)";
  return h;
}

}  // namespace obsctl::host_trajectory
