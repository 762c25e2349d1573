// The fixed-point step of the generated header (common/loop/FIXED_POINT.md): formats
// chosen from the states' ranges, every other signal's bound derived from those formats,
// and the step spelled out as int32 x int16 multiply-adds.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "spec/spec.hpp"

namespace obsctl::codegen {

// How far the state formats reach beyond the largest |x_i|, |xhat_i| seen: the format of
// state i holds peaks(i) * kFixedHeadroom at least.
constexpr double kFixedHeadroom = 2.0;
// At most this many fractional bits for a state: every state format holds +-1 at least.
constexpr int kFixedMaxFrac = 30;

// The header section (C source) of the fixed-point step for spec, K, L, with state i's
// format sized for peaks(i) (the largest |x_i| or |xhat_i| of the double reference over
// every scenario, reference::loopPeaks), and, where peaks has n + m + p entries,
// peaks(n + j) the largest |u_j| and peaks(n + m + j) the largest |e_j| (which decide
// whether products may read u_j's or e_j's top 16 bits; with n entries they never do).
// Throws InputError (field firmware.arithmetic) when the spec is
// outside what the fixed step computes: an integrator other than Euler, an f or g that is
// not a sum of c*v, c*sin(a*v), c*cos(a*v), or a step so large that an increment can
// exceed its state's range.
std::string fixedPointSection(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                              const Eigen::VectorXd& peaks);

// The same section with the formats it chose: value = raw 2^-frac for x_i and xhat_i
// (xFrac), u_j (uFrac) and y_j (yFrac), the numbers the firmware's SAMPLE values are in.
struct FixedPointStep {
  std::vector<int> xFrac, uFrac, yFrac;
  std::string section;
};
FixedPointStep fixedPointStep(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                              const Eigen::VectorXd& peaks);

}  // namespace obsctl::codegen
