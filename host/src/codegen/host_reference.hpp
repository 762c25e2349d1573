// The host reference of the loop a spec's firmware runs: codegen renders its header (for the
// step asked for, whatever the spec's firmware.arithmetic) and reference/ compiles it. The
// fixed step's formats are sized from the Double reference's peaks (loopPeaks), the one
// place codegen runs the loop.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "reference/discrete_reference.hpp"
#include "spec/spec.hpp"

namespace obsctl::codegen {

// obsctl_gains.h for the host's build of the given step; Fixed needs peaks (as loopPeaks
// returns them, or the n state peaks alone), the others ignore them.
reference::LoopHeader hostLoopHeader(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                     reference::Precision precision, const Eigen::VectorXd* peaks = nullptr);

// The peaks of the Double reference over every noise scenario, for steps steps from x0,
// xhat0: n entries, the largest |x_i| or |xhat_i|, then m, the largest |u_j|, then p, the
// largest |e_j| (the innovation y_j - g_j(xhat, u), noise included). What the
// fixed-point state formats are sized from and what decides which products may read a
// signal's top 16 bits (codegen/fixed_point_writer.hpp). Empirical, not a proof: the fixed
// step saturates. Runs the double build in process (codegen/double_loop.hpp), no compiler;
// a spec that loop does not cover goes through compiledLoopPeaks (compiler: as
// reference::compilerCommand takes it).
Eigen::VectorXd loopPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, std::uint32_t steps,
                          const std::string& compiler = {});
// The same peaks from the compiled Double reference (reference/discrete_reference.hpp): for
// the specs the in-process loop does not cover, and the check that it gives the same.
Eigen::VectorXd compiledLoopPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                  std::uint32_t steps, const std::string& compiler = {});

// Steps loopPeaks simulates by default: 10 s at the spec's rate.
std::uint32_t defaultPeakSteps(const Spec& spec);

// The reference of the given step; Fixed sizes its formats by loopPeaks first.
reference::DiscreteReference hostReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                           reference::Precision precision, const std::string& compiler = {});
// The fixed step with the peaks given (not measured here).
reference::DiscreteReference hostReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                           const Eigen::VectorXd& peaks, const std::string& compiler = {});

}  // namespace obsctl::codegen
