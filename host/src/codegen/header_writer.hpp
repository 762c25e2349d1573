// obsctl_gains.h: the only contract between the host and the firmware. Deterministic:
// the same spec and gains give the same bytes.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "spec/noise_scenarios.hpp"
#include "spec/spec.hpp"

namespace obsctl::codegen {

// Every float as a C literal that round-trips in 32-bit: 9 significant digits, 'f' suffix.
std::string floatLiteral(double value);

// With peaks (the double reference's, see codegen::loopPeaks), the header also carries
// the fixed-point step (codegen/fixed_point_writer.hpp); OBSCTL_ARITHMETIC says which step the
// firmware runs: the spec's firmware.arithmetic, which needs peaks when it is "fixed".
// Caveats (what the certificate relies on without proof: a user Jacobian bound sampling
// did not refute) are written into the banner, one per line.
std::string gainsHeader(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                        const Eigen::VectorXd* peaks = nullptr, const std::vector<std::string>& caveats = {});

// What the header's comment says the loop applies for scenario s at rate, on one line
// ("sine140 10% at 140 Hz on y: applied at 140 Hz"); empty for a scenario without noise.
std::string appliedNoise(const NoiseScenario& s, double rate);

// A noise scenario as the header's OBSCTL_NOISE_SCENARIOS gives it to the loop
// (common/loop/obsctl_noise.h): the amplitude's float literal, whether f is scaled too, the
// phase increment at step 0, its growth per step (whole units, then 2^-32 of a unit), and
// the steps before a sweep restarts (0: never). Indexed by OBSCTL_SCENARIO_*.
struct NoisePhase {
  std::string amplitude;
  bool onF = false;
  std::uint32_t inc0 = 0, dinc = 0, dincFrac = 0, steps = 0;
};
std::vector<NoisePhase> noisePhases(const Spec& spec);

// dt * (text), text an expression of the spec over x1..xn, u1..um: parsed again with dt as
// an exact factor (1/rate), so that the constants fold into one before they are printed.
symbolic::Expression dtTimesExpression(const Spec& spec, const std::string& text);

// Whether entry (r, c) of M enters the unrolled hot path: not an exact zero and above the
// float resolution of M (2^-24 of its largest magnitude), as header_writer.cpp explains.
bool keptInHotPath(const Eigen::MatrixXd& M, Eigen::Index r, Eigen::Index c);

}  // namespace obsctl::codegen
