// The continuous-time loop, integrated with DOPRI5 at tight tolerances, so that the
// discrete loop's error (Euler or RK4 at dt, zero-order hold of u and y) can be measured
// on its own:
//   xdot    = A x + B u + nf(t) f(x)
//   xhatdot = A xhat + B u + f(xhat) + L (y - g(xhat, u)),  y = g(x, u) ny(t),  u = -K xhat
// with ny = nf = the scenario's continuous noise factor (nf = 1 when it leaves f alone).
// f and g are evaluated from the spec's expressions (symbolic::Expression::evaluate), not
// from generated C, so this reference shares no code with the loop it checks.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

#include "reference/dopri5.hpp"
#include "spec/spec.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::reference {

struct ContinuousOptions {
  int scenario = 0;  // OBSCTL_SCENARIO_* index
  std::uint32_t steps = 0;
  std::uint32_t decimation = 1;
  Dopri5Options integrator;
};

// Rows at the same times as the discrete reference (t = k / rate, k % decimation == 0,
// k < steps): x and xhat at t, u = -K xhat(t), y = g(x(t), u) ny(t). Stats, if asked for.
trajectory::Trajectory runContinuous(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                     const ContinuousOptions& options, Dopri5Stats* stats = nullptr);

}  // namespace obsctl::reference
