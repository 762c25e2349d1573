// Two trajectories, signal by signal (x, xhat, u, y), matched on the step index.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "trajectory/trajectory.hpp"

namespace obsctl::run {

struct SignalError {
  std::string name;             // "x1", "xhat2", "u1", "y1"
  double maxAbsError = 0.0;
  std::uint32_t maxAbsErrorStep = 0;
  double peak = 0.0;            // max |value| of the signal in A, the reference
  double relativeError = 0.0;   // maxAbsError / peak (maxAbsError itself when peak is 0)
  std::optional<std::uint32_t> firstStepOver;  // first step with |a - b| > tol * peak
};

struct Comparison {
  std::vector<SignalError> signals;
  std::size_t matched = 0;   // steps present in both
  std::size_t onlyA = 0, onlyB = 0;
  bool over() const;
};

// Throws InputError (naming pathB) when the dimensions differ or no step is common.
Comparison compareTrajectories(const trajectory::Trajectory& a, const trajectory::Trajectory& b, double tol,
                               const std::string& pathA, const std::string& pathB);

std::string formatComparison(const Comparison& c, double tol);

}  // namespace obsctl::run
