// The fixed-point step of the generated header (common/loop/FIXED_POINT.md): formats
// chosen from the states' ranges, every other signal's bound derived from those formats,
// and the step spelled out as int32 x int16 multiply-adds.
#pragma once

#include <Eigen/Dense>
#include <gmpxx.h>
#include <string>
#include <vector>

#include "spec/spec.hpp"

namespace obsctl::codegen {

// How far the state formats reach beyond the largest |x_i|, |xhat_i| seen: the format of
// state i holds peaks(i) * kFixedHeadroom at least.
constexpr double kFixedHeadroom = 2.0;
// At most this many fractional bits for a state: every state format holds +-1 at least.
constexpr int kFixedMaxFrac = 30;
// The largest peak a fixed-point state is sized for: 2^60 (with the headroom, format 2^-(-30),
// the coarsest the generator places a sum in). Past it, or not finite, the double reference
// diverges at the rate and no format holds the state.
bool fixedPointPeakFits(double peak);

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

// The error of one fixed-point step against the exact Euler step it implements
// (FIXED_POINT.md, "Rounding bound"), derived by the generator from its own formats,
// coefficients and roundings, in exact rationals. With z = (x, e), e = x - xhat, and z+ the
// exact step from the same held state (the spec's A, B, f, g, the given K, L, dt = 1 / rate,
// and the noise factor the step applies, 1 + a s with |a s| <= amplitude):
//   w = z_fixed+ - z+,  w_i in [lo_i - r_i, hi_i + r_i],  r_i = sum_j rel[i][j] |z_j|,
// for every state the formats hold, as long as no state update saturates.
// rel carries what grows with the state (coefficient rounding, the entries the hot path
// drops, the noise factor's effect on a rounding); lo, hi what does not (the floors of the
// products and shifts, the sine table's OBSCTL_FX_SIN_ERR).
struct FixedPointRounding {
  std::vector<mpq_class> lo, hi;            // 2n, value units
  std::vector<std::vector<mpq_class>> rel;  // 2n x 2n
  std::vector<int> stateFrac;               // n: x_i and xhat_i are raw 2^-frac, within +-2^(31 - frac)
  mpq_class amplitudeY, amplitudeF;         // the largest |a s| the step applies to y and to f
};

// The rounding of the step fixedPointSection generates for these arguments, in noise
// scenario `scenario` (OBSCTL_SCENARIO_* index). Throws as fixedPointSection.
FixedPointRounding fixedPointRounding(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                      const Eigen::VectorXd& peaks, int scenario);

}  // namespace obsctl::codegen
