// The loop of a spec and gains run on the host as a trajectory (obsctl simulate), with the
// firmware's columns and sampling so that it lines up frame by frame with the firmware's
// run: the discrete loop in one precision (common/loop compiled for the spec), the
// continuous-time loop (DOPRI5), or HIL timing (the plant in double, the chip's half in
// float, docs/hil.md).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "reference/discrete_reference.hpp"
#include "spec/spec.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::host_trajectory {

enum class Model { Discrete, Continuous, HilTiming };

struct Request {
  Model model = Model::Discrete;
  reference::Precision precision = reference::Precision::Double;  // Discrete only
  int scenario = 0;                      // OBSCTL_SCENARIO_*
  std::uint32_t steps = 0;
  std::uint32_t decimation = 1;          // every Nth step is a row
  std::vector<std::uint32_t> heldYSteps; // HilTiming: the steps whose y a run held (hil/timing_csv)
  std::string compiler;                  // as reference::compilerCommand takes it
};

struct HostTrajectory {
  trajectory::Trajectory trajectory;
  std::string model;  // what ran, in words: "discrete float (common/loop, euler at 1000 Hz)"
};

// Throws reference::CompileError when the loop does not build.
HostTrajectory simulate(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, const Request& request);

}  // namespace obsctl::host_trajectory
