// The loop's double build (reference::Precision::Double: common/loop compiled with
// OBSCTL_REAL_DOUBLE against the header) run in process, without a C compiler: the header's
// own expressions (hot_path.hpp) evaluated as the compiled C computes them, the step in
// obsctl_loop_step's order, the noise phase in obsctl_noise.c's integer arithmetic. Its
// trajectories are the compiled reference's bit for bit (tests/host/codegen/double_loop_test.cpp
// compares the two over every scenario of several specs). What sizes the fixed-point formats
// (host_reference.hpp, loopPeaks).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "codegen/hot_path.hpp"
#include "spec/spec.hpp"
#include "symbolic/c_expr.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::codegen {

class DoubleLoop {
 public:
  DoubleLoop(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L);

  // Why this loop is not the compiled one for the spec (the RK4 step, which it does not
  // implement; a libm call on a constant, which a compiler may fold differently); empty
  // when it is. run() throws std::logic_error unless empty.
  const std::string& notCovered() const { return notCovered_; }

  // Step k's record, as the compiled driver reports it: the state at the start of the step
  // and the u, y it used (2n + m + p values: x, xhat, u, y).
  using Row = std::function<void(std::uint32_t step, const double* values)>;
  // Steps 0 .. steps-1 of scenario s (OBSCTL_SCENARIO_* index) from x0, xhat0.
  void run(int scenario, std::uint32_t steps, const Row& row) const;
  // The same as reference::DiscreteReference::run: every step k with k % decimation == 0.
  trajectory::Trajectory trajectory(int scenario, std::uint32_t steps, std::uint32_t decimation) const;

 private:
  int n_, m_, p_;
  double rate_;
  std::string notCovered_;
  HotSlots slots_;
  std::vector<symbolic::CProgram> control_, plant_, observer_, gOfX_, gOfXhat_;
  std::vector<std::pair<int, symbolic::CProgram>> dtBu_;  // row, value
  std::vector<double> x0_, xhat0_;
  struct Noise {
    double amplitude;
    bool onF;
    std::uint32_t inc0, dinc, dincFrac, steps;
  };
  std::vector<Noise> noise_;
};

}  // namespace obsctl::codegen
